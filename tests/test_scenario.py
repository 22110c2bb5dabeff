"""Scenes: validation of every field, the flat dict of docs/core-interface.md, editing,
scene files, and the scene check (each finding triggered by a scene built for it)."""

import dataclasses
import math
import re

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings

import deem
from deem import checks, theory
from deem.files import RunPlan, load_run_plan, save_scene
from deem.testing import runnable_scenes, scenes

PAPER = deem.Material.konagai1996()


def stiff(density: float = 25.0) -> deem.Material:
    """A material with light grains and stiff contacts: no warnings for cm grains."""
    return deem.Material(
        density=density,
        normal_stiffness=1e6,
        tangential_stiffness=3e5,
        normal_damping=0.0,
        tangential_damping=0.0,
        friction=0.5,
    )


def scene(**changes) -> deem.Scene:
    values = {
        "particles": [deem.Disk(0.0, 0.011, r=0.01)],
        "walls": [deem.Wall()],
        "material": stiff(),
        "dt": 1e-5,
    }
    values.update(changes)
    return deem.Scene(**values)


def raises(kind, message):
    return pytest.raises(kind, match=re.escape(message))


# --- validation --------------------------------------------------------------------

MATERIAL = {
    "density": 2.0e4,
    "normal_stiffness": 3.0e4,
    "tangential_stiffness": 1.0e4,
    "normal_damping": 5.0,
    "tangential_damping": 5.0,
    "friction": 1.0,
}


@pytest.mark.parametrize("name", list(MATERIAL))
@pytest.mark.parametrize("value", [math.nan, math.inf, -1.0])
def test_material_refuses_non_finite_and_negative(name, value):
    rule = "> 0" if name in ("density", "normal_stiffness") else ">= 0"
    with raises(ValueError, f"material.{name} must be finite and {rule}, got {value}"):
        deem.Material(**{**MATERIAL, name: value})


@pytest.mark.parametrize("name", list(MATERIAL))
def test_material_zero_is_refused_only_where_it_breaks_the_law(name):
    if name in ("density", "normal_stiffness"):
        with raises(ValueError, f"material.{name} must be finite and > 0, got 0.0"):
            deem.Material(**{**MATERIAL, name: 0.0})
    else:
        assert getattr(deem.Material(**{**MATERIAL, name: 0}), name) == 0.0


@pytest.mark.parametrize("value", ["1", None, True, [1.0]])
def test_material_wrong_types(value):
    with raises(TypeError, f"material.friction must be a real number, got {value!r}"):
        deem.Material(**{**MATERIAL, "friction": value})


def test_konagai1996_is_table_1_as_printed():
    assert PAPER == deem.Material(**MATERIAL)
    assert "doubtful" in deem.Material.konagai1996.__doc__


def test_restitution_holds_at_the_reference_mass_and_grows_with_mass():
    material = deem.Material.with_restitution(
        0.6,
        reference_mass=2.0,
        density=1e3,
        normal_stiffness=1e5,
        tangential_stiffness=3e4,
        tangential_damping=0.0,
        friction=0.5,
    )
    # The dashpot is the closed-form inverse (theory); the restitution comes back to
    # rounding at the reference mass, and varies with the pair's effective mass.
    assert material.normal_damping == theory.damping_from_restitution(0.6, 1e5, 2.0)
    assert material.restitution(2.0) == pytest.approx(0.6, rel=1e-12)
    assert material.restitution(1.0) < 0.6 < material.restitution(4.0)
    with raises(ValueError, "restitution must be in (0, 1], got 1.5"):
        deem.Material.with_restitution(
            1.5,
            1.0,
            density=1.0,
            normal_stiffness=1.0,
            tangential_stiffness=1.0,
            tangential_damping=0.0,
            friction=0.0,
        )


@pytest.mark.parametrize(
    ("make", "kind", "message"),
    [
        (
            lambda: deem.Ellipse(0, 0, 1, 1, material="rock"),
            TypeError,
            "ellipse.material must be a Material or None, got 'rock'",
        ),
        (
            lambda: deem.Disk(0, 0, 1, omega=math.nan),
            ValueError,
            "disk.omega must be finite, got nan",
        ),
        (lambda: deem.Disk(0, 0, 1, vx=math.inf), ValueError, "disk.vx must be finite, got inf"),
        (
            lambda: deem.Wall(normal=(math.nan, 1.0)),
            ValueError,
            "wall.normal[0] must be finite, got nan",
        ),
        (
            lambda: deem.Wall(material=1.0),
            TypeError,
            "wall.material must be a Material or None, got 1.0",
        ),
        (
            lambda: deem.GrowingSine(rate=0.0, frequency=1.0),
            ValueError,
            "excitation.rate must be finite and > 0, got 0.0",
        ),
        (
            lambda: deem.GrowingSine(rate=1.0, frequency=-2.0),
            ValueError,
            "excitation.frequency must be finite and > 0, got -2.0",
        ),
        (
            lambda: deem.GrowingSine(rate=1.0, frequency=1.0, direction=(0, 0)),
            ValueError,
            "excitation.direction must be a nonzero finite vector, got (0.0, 0.0)",
        ),
        (
            lambda: deem.Sine(amplitude=math.nan, frequency=1.0),
            ValueError,
            "excitation.amplitude must be finite and > 0, got nan",
        ),
        (
            lambda: deem.Sine(amplitude=1.0, frequency="4 Hz"),
            TypeError,
            "excitation.frequency must be a real number, got '4 Hz'",
        ),
        (
            lambda: deem.HalfSinePulse(amplitude=1.0, duration=0.0),
            ValueError,
            "excitation.duration must be finite and > 0, got 0.0",
        ),
        (
            lambda: deem.HalfSinePulse(amplitude=1.0, duration=1.0, start=-1.0),
            ValueError,
            "excitation.start must be finite and >= 0, got -1.0",
        ),
        (
            lambda: deem.Accelerogram(time=[], acceleration=[]),
            ValueError,
            "excitation.time must hold at least one sample, got 0",
        ),
        (
            lambda: deem.Accelerogram(time=[0.0, 1.0, 1.0], acceleration=[0, 0, 0]),
            ValueError,
            "excitation.time must be strictly increasing, got time[2] = 1.0 after 1.0",
        ),
        (
            lambda: deem.Accelerogram(time=[0.0, 1.0], acceleration=[0.0, 1.0, 2.0]),
            ValueError,
            "excitation.acceleration must have shape [2], got [3]",
        ),
        (
            lambda: deem.Accelerogram(time=[0.0, 1.0], acceleration=[[0, 0, 0], [1, 1, 1]]),
            ValueError,
            "excitation.acceleration must have shape [2, 2], got [2, 3]",
        ),
        (
            lambda: deem.Accelerogram(time=[0.0, math.inf], acceleration=[0, 0]),
            ValueError,
            "excitation.time[1] must be finite, got inf",
        ),
        (
            lambda: deem.Accelerogram(time=[0.0, 1.0], acceleration=[[0, 0], [0, math.nan]]),
            ValueError,
            "excitation.acceleration[1][1] must be finite, got nan",
        ),
        (
            lambda: deem.Accelerogram(time=[0.0, 1.0], acceleration=["a", "b"]),
            TypeError,
            "excitation.acceleration must be an array of numbers",
        ),
        (
            lambda: deem.Preload(0, 0, (0.0, 0.0)),
            ValueError,
            "preload.j must be > preload.i = 0, got 0",
        ),
        (
            lambda: deem.Preload(-1, 0, (0.0, 0.0), wall=True),
            ValueError,
            "preload.i must be >= 0, got -1",
        ),
        (
            lambda: deem.Preload(0, 1.0, (0.0, 0.0)),
            TypeError,
            "preload.j must be an integer, got 1.0",
        ),
        (
            lambda: deem.Preload(0, 1, (0.0, math.nan)),
            ValueError,
            "preload.spring[1] must be finite",
        ),
        (lambda: deem.Preload(0, 1, (0.0, 0.0), wall=1), TypeError, "preload.wall must be a bool"),
    ],
)
def test_dataclasses_name_the_field_and_the_value(make, kind, message):
    with raises(kind, message):
        make()


@pytest.mark.parametrize(
    ("changes", "kind", "message"),
    [
        ({"particles": []}, ValueError, "scene.particles must not be empty, got 0 particles"),
        ({"particles": deem.Disk(0, 1, 1)}, TypeError, "scene.particles must be a sequence"),
        (
            {"particles": [deem.Wall()]},
            TypeError,
            "scene.particles[0] must be an Ellipse or a Disk",
        ),
        ({"walls": [deem.Disk(0, 1, 1)]}, TypeError, "scene.walls[0] must be a Wall"),
        ({"dt": 0.0}, ValueError, "scene.dt must be finite and > 0, got 0.0"),
        ({"dt": -1e-4}, ValueError, "scene.dt must be finite and > 0, got -0.0001"),
        ({"dt": math.nan}, ValueError, "scene.dt must be finite and > 0, got nan"),
        ({"dt": "1e-4"}, TypeError, "scene.dt must be a real number, got '1e-4'"),
        ({"material": MATERIAL}, TypeError, "scene.material must be a Material"),
        ({"gravity": (0.0, math.inf)}, ValueError, "scene.gravity[1] must be finite, got inf"),
        ({"gravity": -9.81}, TypeError, "scene.gravity must be a pair of numbers, got -9.81"),
        ({"excitation": "none"}, TypeError, "scene.excitation must be an excitation, got 'none'"),
        ({"time": math.nan}, ValueError, "scene.time must be finite, got nan"),
        ({"step": -3}, ValueError, "scene.step must be >= 0, got -3"),
        ({"step": 1.5}, TypeError, "scene.step must be an integer, got 1.5"),
        (
            {"contact_method": "pw"},
            ValueError,
            "scene.contact_method must be 'chord' or 'perram-wertheim', got 'pw'",
        ),
        (
            {"contact_method": None},
            TypeError,
            "scene.contact_method must be 'chord' or 'perram-wertheim', got None",
        ),
        (
            {"reference_position": [[0.0, 0.0], [1.0, 1.0]]},
            ValueError,
            "scene.reference_position must have shape [1, 2], got [2, 2]",
        ),
        (
            {"reference_angle": [math.nan]},
            ValueError,
            "scene.reference_angle[0] must be finite, got nan",
        ),
        (
            {"preloads": [deem.Preload(0, 1, (0.0, 0.0))]},
            ValueError,
            "scene.preloads[0].j must be < 1 particles, got 1",
        ),
        (
            {"preloads": [deem.Preload(0, 3, (0.0, 0.0), wall=True)]},
            ValueError,
            "scene.preloads[0].j must be < 1 walls, got 3",
        ),
        (
            {"preloads": [deem.Preload(0, 0, (0.0, 0.0), wall=True)] * 2},
            ValueError,
            "scene.preloads[1] repeats the contact (0, 0)",
        ),
        (
            {
                "particles": [deem.Disk(0, 1, 1, bonded=True)],
                "preloads": [deem.Preload(0, 0, (0.0, 0.0), wall=True)],
            },
            ValueError,
            "scene.preloads[0] joins bonded particle 0 to wall 0",
        ),
    ],
)
def test_scene_names_the_field_and_the_value(changes, kind, message):
    with raises(kind, message):
        scene(**changes)


def test_a_grain_naming_the_scene_material_is_one_naming_none():
    named = scene(particles=[deem.Disk(0.0, 0.011, r=0.01, material=stiff())])
    assert named.particles[0].material is None
    assert named == scene()


# --- excitations against their formulas --------------------------------------------


def test_excitation_formulas():
    grow = deem.GrowingSine(rate=2.0, frequency=5.0, direction=(0.0, 3.0))
    t = 0.25 / 5.0 + np.arange(4) / 5.0  # the sine's crests: sin = 1
    np.testing.assert_allclose(grow.base_acceleration(t)[:, 1], 2.0 * t, rtol=1e-15)
    assert np.all(grow.base_acceleration(t)[:, 0] == 0.0)
    np.testing.assert_array_equal(grow.current_amplitude(t), 2.0 * t)
    assert grow.direction == (0.0, 1.0)

    sine = deem.Sine(amplitude=3.0, frequency=2.0)
    assert sine.base_acceleration(0.125)[0] == pytest.approx(3.0, rel=1e-15)
    assert sine.base_acceleration(0.5)[0] == pytest.approx(0.0, abs=1e-14)

    pulse = deem.HalfSinePulse(amplitude=4.0, duration=0.2, start=1.0)
    assert pulse.frequency == 2.5
    a = pulse.base_acceleration([0.99, 1.1, 1.21])[:, 0]
    assert a[0] == 0.0 and a[2] == 0.0 and a[1] == pytest.approx(4.0, rel=1e-15)
    np.testing.assert_array_equal(pulse.current_amplitude([0.99, 1.1, 1.21]), [0.0, 4.0, 0.0])

    assert deem.NoExcitation().frequency is None
    assert deem.NoExcitation().base_acceleration([1.0, 2.0]).shape == (2, 2)


def test_accelerogram_interpolates_and_reads_csv(tmp_path):
    record = deem.Accelerogram(
        time=[0.0, 1.0, 3.0], acceleration=[[0.0, 1.0], [2.0, 0.0], [0.0, 0.0]]
    )
    a = record.base_acceleration([-0.5, 0.5, 2.0, 3.0, 3.5])
    np.testing.assert_allclose(a, [[0, 0], [1.0, 0.5], [1.0, 0.0], [0, 0], [0, 0]], rtol=1e-15)
    np.testing.assert_allclose(record.current_amplitude(0.5), math.hypot(1.0, 0.5), rtol=1e-15)
    (tmp_path / "two.csv").write_text("time,acc\n0,0\n0.5,100\n1,0\n")
    two = deem.Accelerogram.from_csv(tmp_path / "two.csv", scale=0.01)  # gal -> m/s^2
    np.testing.assert_array_equal(two.acceleration, [[0, 0], [1.0, 0], [0, 0]])
    (tmp_path / "three.csv").write_text("0,1,2\n1,3,4\n")
    three = deem.Accelerogram.from_csv(tmp_path / "three.csv")
    assert three == deem.Accelerogram(time=[0.0, 1.0], acceleration=[[1, 2], [3, 4]])
    (tmp_path / "bad.csv").write_text("0,1,2,3\n")
    with raises(ValueError, "an accelerogram CSV has 2 or 3 columns, got 4"):
        deem.Accelerogram.from_csv(tmp_path / "bad.csv")


# --- the flat dict -----------------------------------------------------------------


def test_to_flat_has_the_contract_keys_shapes_and_dtypes():
    rubber = stiff(density=50.0)
    s = scene(
        particles=[
            deem.Disk(0.0, 0.011, r=0.01),
            deem.Ellipse(0.05, 0.02, a=0.015, b=0.01, angle=0.3, bonded=True, material=rubber),
        ],
        walls=[deem.Wall(), deem.Wall(point=(1.0, 0.0), normal=(-1.0, 0.0), material=rubber)],
        excitation=deem.GrowingSine(rate=1.97, frequency=4.0),
        preloads=[deem.Preload(0, 0, (0.5, 0.0), wall=True), deem.Preload(0, 1, (0.0, 0.1))],
    )
    flat = s.to_flat()
    expected = {
        "shape": (np.uint8, (2,)),
        "position": (np.float64, (2, 2)),
        "semi_axes": (np.float64, (2, 2)),
        "angle": (np.float64, (2,)),
        "velocity": (np.float64, (2, 2)),
        "omega": (np.float64, (2,)),
        "bonded": (np.bool_, (2,)),
        "material": (np.uint32, (2,)),
        "wall_point": (np.float64, (2, 2)),
        "wall_normal": (np.float64, (2, 2)),
        "wall_material": (np.uint32, (2,)),
        "materials": (np.float64, (2, 6)),
        "gravity": (np.float64, (2,)),
        "history_i": (np.uint32, (2,)),
        "history_j": (np.uint32, (2,)),
        "history_spring": (np.float64, (2, 2)),
    }
    assert set(flat) == set(expected) | {"dt", "excitation", "time", "step", "contact_method"}
    for key, (dtype, shape) in expected.items():
        assert flat[key].dtype == dtype and flat[key].shape == shape, key
    np.testing.assert_array_equal(flat["shape"], [0, 1])
    np.testing.assert_array_equal(flat["semi_axes"], [[0.01, 0.01], [0.015, 0.01]])
    np.testing.assert_array_equal(flat["material"], [0, 1])
    np.testing.assert_array_equal(flat["wall_material"], [0, 1])
    np.testing.assert_array_equal(flat["materials"][1], rubber.row())
    # Sorted as the kernel wants them: (0, 1) before (0, wall 0 = n + 0 = 2).
    np.testing.assert_array_equal(flat["history_j"], [1, 2])
    assert flat["excitation"]["kind"] == "growing_sine"
    assert flat["dt"] == 1e-5 and flat["time"] == 0.0 and flat["step"] == 0
    assert deem.Scene.from_flat(flat) == s


def test_empty_walls_and_preloads_keep_their_column_shapes():
    flat = scene(walls=[]).to_flat()
    assert flat["wall_point"].shape == (0, 2) and flat["history_spring"].shape == (0, 2)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenes())
def test_flat_round_trip(s):
    assert deem.Scene.from_flat(s.to_flat()) == s


# --- editing -----------------------------------------------------------------------


def row_of_disks(n: int = 4) -> deem.Scene:
    particles = [deem.Disk(0.02 * k, 0.01, r=0.01, vx=0.1) for k in range(n)]
    preloads = [deem.Preload(k, k + 1, (0.0, float(k))) for k in range(n - 1)]
    preloads += [deem.Preload(k, 0, (float(k), 0.0), wall=True) for k in range(n)]
    return scene(particles=particles, preloads=preloads, reference_angle=np.arange(n) * 1.0)


def test_remove_renumbers_preloads_and_references():
    s = row_of_disks()
    for which in ([1], [False, True, False, False], lambda p: abs(p.x - 0.02) < 1e-9):
        trimmed = s.remove(which)
        assert [p.x for p in trimmed.particles] == [0.0, 0.04, 0.06]
        assert {(p.i, p.j, p.wall, p.spring) for p in trimmed.preloads} == {
            (1, 2, False, (0.0, 2.0)),
            (0, 0, True, (0.0, 0.0)),
            (1, 0, True, (2.0, 0.0)),
            (2, 0, True, (3.0, 0.0)),
        }
        np.testing.assert_array_equal(trimmed.reference_angle, [0.0, 2.0, 3.0])
    with raises(ValueError, "particle index must be in [0, 4), got 4"):
        s.remove([4])


def test_bond_fixes_grains_and_drops_their_fixed_pairs():
    bonded = row_of_disks().bond([0, 1])
    assert [p.bonded for p in bonded.particles] == [True, True, False, False]
    assert bonded.particles[0].vx == 0.0 and bonded.particles[2].vx == 0.1
    pairs = {(p.i, p.j, p.wall) for p in bonded.preloads}
    assert pairs == {(1, 2, False), (2, 3, False), (2, 0, True), (3, 0, True)}


def test_rezero_and_replace():
    s = scene(time=3.0, step=30000, reference_angle=[1.0], contact_method="perram-wertheim")
    fresh = s.rezero()
    assert (fresh.time, fresh.step, fresh.reference_angle) == (0.0, 0, None)
    assert fresh.contact_method == "perram-wertheim"
    assert fresh.remove([]).bond([0]).contact_method == "perram-wertheim"
    shaken = fresh.replace(excitation=deem.Sine(amplitude=1.0, frequency=2.0), material=PAPER)
    assert shaken.material == PAPER and shaken.particles == s.particles


# --- files -------------------------------------------------------------------------


@settings(
    max_examples=40,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(scenes())
def test_file_round_trips(tmp_path, s):
    for name in ("scene.toml", "scene.json"):
        s.save(tmp_path / name)
        assert deem.Scene.load(tmp_path / name) == s


def test_the_issue_example_reads_from_toml(tmp_path):
    path = tmp_path / "ellipse.toml"
    path.write_text(
        """
dt = 1e-4
[material]
density = 2.0e4
normal_stiffness = 3.0e4
tangential_stiffness = 1.0e4
normal_damping = 5
tangential_damping = 5
friction = 1
[materials.base]
density = 1.0
normal_stiffness = 6.0e4
tangential_stiffness = 1.0e4
normal_damping = 5
tangential_damping = 5
friction = 0.5
[excitation]
kind = "growing_sine"
rate = 1.97
frequency = 4
[[walls]]
material = "base"
[[particles]]
shape = "ellipse"
x = 0
y = 0.0101
a = 0.015
b = 0.010
[run]
duration = 5.0
record_every = 0.01
"""
    )
    s = deem.Scene.load(path)
    assert s.particles == (deem.Ellipse(0.0, 0.0101, 0.015, 0.010),)
    assert s.walls[0].material.normal_stiffness == 6.0e4
    assert s.excitation == deem.GrowingSine(rate=1.97, frequency=4.0)
    assert load_run_plan(path) == RunPlan(duration=5.0, record_every=0.01)


@pytest.mark.parametrize(
    ("text", "kind", "message"),
    [
        ("dt = 1e-4\nradius = 1\n", ValueError, "radius is not a known scene key"),
        (
            "particles = []\n[material]\n" + "".join(f"{k} = 1\n" for k in MATERIAL),
            ValueError,
            "dt is missing",
        ),
        (
            "dt = 1e-4\nparticles = [{shape = 'disk', x = 0, y = 0, r = 1, radius = 2}]\n"
            + "[material]\n"
            + "".join(f"{k} = 1\n" for k in MATERIAL),
            ValueError,
            "particles[0].radius is not a known key",
        ),
        (
            "dt = 1e-4\nparticles = [{shape = 'disc', x = 0, y = 0, r = 1}]\n[material]\n"
            + "".join(f"{k} = 1\n" for k in MATERIAL),
            ValueError,
            "particles[0].shape must be 'ellipse' or 'disk', got 'disc'",
        ),
        (
            "dt = 1e-4\nparticles = [{shape = 'disk', x = 0, y = 0}]\n[material]\n"
            + "".join(f"{k} = 1\n" for k in MATERIAL),
            ValueError,
            "particles[0].r is missing",
        ),
        (
            "dt = 1e-4\nparticles = [{shape = 'disk', x = 0, y = 0, r = -1}]\n[material]\n"
            + "".join(f"{k} = 1\n" for k in MATERIAL),
            ValueError,
            "particles[0]: disk.r must be finite and > 0, got -1.0",
        ),
        (
            "dt = 1e-4\nparticles = [{shape = 'disk', x = 0, y = 0, r = 1, material = 'x'}]\n"
            "[material]\n" + "".join(f"{k} = 1\n" for k in MATERIAL),
            ValueError,
            "particles[0].material names no [materials] entry: 'x'",
        ),
        (
            "dt = 1e-4\nparticles = []\n[material]\ndensity = 1\nyoung = 1\n",
            ValueError,
            "material.young is not a known key",
        ),
        (
            "dt = 1e-4\nparticles = []\n[material]\ndensity = 1\n",
            ValueError,
            "material.normal_stiffness is missing",
        ),
        (
            "dt = 1e-4\nparticles = [{shape = 'disk', x = 0, y = 0, r = 1}]\n[material]\n"
            + "".join(f"{k} = 1\n" for k in MATERIAL)
            + "[excitation]\nkind = 'sine'\nrate = 1\n",
            ValueError,
            "excitation.rate is not a known key",
        ),
        (
            "dt = 1e-4\nparticles = [{shape = 'disk', x = 0, y = 0, r = 1}]\n[material]\n"
            + "".join(f"{k} = 1\n" for k in MATERIAL)
            + "[excitation]\nkind = 'quake'\n",
            ValueError,
            "excitation.kind must be one of",
        ),
        (
            "dt = 1e-4\nparticles = [{shape = 'disk', x = 0, y = 0, r = 1}]\n[material]\n"
            + "".join(f"{k} = 1\n" for k in MATERIAL)
            + "[[walls]]\npoint = [0, 0]\nnorm = [0, 1]\n",
            ValueError,
            "walls[0].norm is not a known key",
        ),
        (
            "dt = 1e-4\nparticles = [{shape = 'disk', x = 0, y = 0, r = 1}]\n[material]\n"
            + "".join(f"{k} = 1\n" for k in MATERIAL)
            + "[run]\nduration = 1\nevery = 1\n",
            ValueError,
            "run.every is not a known key",
        ),
        (
            "dt = 1e-4\nparticles = [{shape = 'disk', x = 0, y = 0, r = 1}]\n[material]\n"
            + "".join(f"{k} = 1\n" for k in MATERIAL)
            + "[[preloads]]\ni = 0\nj = 0\nforce = [0, 0]\n",
            ValueError,
            "preloads[0].force is not a known key",
        ),
        (
            "dt = 1e-4\nparticles = [{shape = 'disk', x = 0, y = 0, r = 1}]\n[material]\n"
            "density = 'heavy'\n" + "".join(f"{k} = 1\n" for k in list(MATERIAL)[1:]),
            TypeError,
            "material: material.density must be a real number, got 'heavy'",
        ),
        ("dt = 1e-4\n[material\n", ValueError, "not a valid TOML scene file"),
    ],
)
def test_bad_files_are_refused_naming_the_key(tmp_path, text, kind, message):
    path = tmp_path / "scene.toml"
    path.write_text(text)
    with raises(kind, message):
        deem.Scene.load(path)


def test_truncated_and_misnamed_files_are_refused(tmp_path):
    s = row_of_disks()
    s.save(tmp_path / "scene.json")
    text = (tmp_path / "scene.json").read_text()
    (tmp_path / "cut.json").write_text(text[: len(text) // 2])
    with raises(ValueError, "not a valid JSON scene file"):
        deem.Scene.load(tmp_path / "cut.json")
    with raises(ValueError, "scene file must end in .toml or .json"):
        s.save(tmp_path / "scene.yaml")


def test_save_leaves_no_temporary_file_and_writes_the_run_table(tmp_path):
    plan = RunPlan(duration=2.0, record_every=0.01, particles_every=0.1)
    save_scene(row_of_disks(), tmp_path / "scene.toml", run=plan)
    assert [p.name for p in tmp_path.iterdir()] == ["scene.toml"]
    assert load_run_plan(tmp_path / "scene.toml") == plan


# --- the scene check ---------------------------------------------------------------


def topics(s: deem.Scene) -> dict[str, str]:
    return {f.topic: f.severity for f in s.check()}


def test_critical_step_of_disks_is_the_closed_form():
    # One free disk against a wall: the normal mode k_n/m and the rolling mode 3 k_t/m
    # (translation plus rotation about the contact) decouple; dt_c = 2/omega exactly.
    m = stiff().density * math.pi * 0.01**2
    assert checks.critical_time_step(scene()) == pytest.approx(2.0 * math.sqrt(m / 1e6), rel=1e-12)
    rolling = scene(material=dataclasses.replace(stiff(), tangential_stiffness=1e6))
    assert checks.critical_time_step(rolling) == pytest.approx(2.0 * math.sqrt(m / 3e6), rel=1e-12)
    # Two free disks: effective mass m/2.
    pair = scene(particles=[deem.Disk(0.0, 0.011, r=0.01), deem.Disk(0.03, 0.011, r=0.01)])
    assert checks.critical_time_step(pair) == pytest.approx(2.0 * math.sqrt(m / 2e6), rel=1e-12)


def test_critical_step_of_an_elongated_ellipse_matches_the_rigid_body_eigenproblem():
    # Independent computation: the full 3x3 problem M^-1 K (x, y, theta) for a contact
    # at each of 4000 boundary points of a 10:1 ellipse, K = k_n g_n g_n^T + k_t g_t g_t^T.
    a, b, k_n, k_t = 0.05, 0.005, 1e6, 3e5
    s = scene(particles=[deem.Ellipse(0.0, 0.006, a, b)])
    m = stiff().density * math.pi * a * b
    inertia = m * (a * a + b * b) / 4.0
    largest = 0.0
    for t in np.linspace(0.0, 2.0 * math.pi, 4000):
        r = np.array([a * math.cos(t), b * math.sin(t)])
        n = np.array([math.cos(t) / a, math.sin(t) / b])
        n /= np.linalg.norm(n)
        tangent = np.array([-n[1], n[0]])
        g_n = np.array([*n, r[0] * n[1] - r[1] * n[0]])
        g_t = np.array([*tangent, r[0] * tangent[1] - r[1] * tangent[0]])
        stiffness = k_n * np.outer(g_n, g_n) + k_t * np.outer(g_t, g_t)
        inv_sqrt_m = np.diag(1.0 / np.sqrt([m, m, inertia]))
        largest = max(largest, np.linalg.eigvalsh(inv_sqrt_m @ stiffness @ inv_sqrt_m).max())
    # The check samples 33 points on the quarter: 1e-3 covers its sampling error.
    assert checks.critical_time_step(s) == pytest.approx(2.0 / math.sqrt(largest), rel=1e-3)
    # and the rotation makes it tighter than the translation alone by ~2x.
    assert checks.critical_time_step(s) < 0.6 * 2.0 * math.sqrt(m / k_n)


def test_time_step_findings():
    critical = checks.critical_time_step(scene())
    assert topics(scene(dt=1.01 * critical))["time_step"] == "error"
    assert topics(scene(dt=0.5 * critical))["time_step"] == "warning"
    assert topics(scene(dt=0.05 * critical))["time_step"] == "note"


def test_frequency_finding_flags_the_papers_single_ellipse():
    paper = deem.Scene(
        particles=[deem.Ellipse(0.0, 0.0101, a=0.015, b=0.010)],
        walls=[deem.Wall()],
        material=PAPER,
        excitation=deem.GrowingSine(rate=1.97, frequency=4.0),
        dt=1e-4,
    )
    found = topics(paper)
    assert found["frequency"] == "warning" and found["static_overlap"] == "warning"
    assert found["time_step"] == "note"
    # Light grains on stiff contacts: the contact frequency is ~1 kHz.
    light = scene(excitation=deem.GrowingSine(rate=1.97, frequency=4.0))
    assert topics(light)["frequency"] == "note"


def test_column_frequency_matches_the_chain_eigenvalues():
    # N disks stacked on a floor: a chain of N masses and N springs, fixed at the base.
    n, r = 6, 0.01
    column = scene(
        particles=[deem.Disk(0.0, r * (2 * k + 1), r=r) for k in range(n)],
        material=PAPER,
        excitation=deem.Sine(amplitude=1.0, frequency=2.0),
        dt=1e-4,
    )
    message = next(f.message for f in column.check() if f.topic == "frequency")
    reported = float(re.search(r"about ([0-9.e+-]+) Hz", message).group(1))
    m = PAPER.density * math.pi * r * r
    chain = 2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1)
    chain[-1, -1] = 1.0  # free top
    lowest = math.sqrt(np.linalg.eigvalsh(chain).min() * PAPER.normal_stiffness / m) / (2 * math.pi)
    assert reported == pytest.approx(lowest, rel=2e-3)  # printed to 3 digits


def test_overlap_findings():
    deep = scene(particles=[deem.Disk(0.0, 0.02, r=0.01), deem.Disk(0.001, 0.02, r=0.01)])
    assert topics(deep)["initial_overlap"] == "error"
    modest = scene(particles=[deem.Disk(0.0, 0.02, r=0.01), deem.Disk(0.019, 0.02, r=0.01)])
    assert topics(modest)["initial_overlap"] == "warning"
    resting = scene(particles=[deem.Disk(0.0, 0.0099999, r=0.01)])
    assert topics(resting)["initial_overlap"] == "note"
    assert "initial_overlap" not in topics(scene())


def test_overlaps_are_the_kernels_and_containment_is_an_error():
    # Two equal ellipses on their common major axis, 1 mm overlap (the chord method
    # gives 2a - d exactly); a third above them, short of touching, is no contact.
    pair = scene(
        particles=[
            deem.Ellipse(0.0, 0.1, 0.03, 0.01),
            deem.Ellipse(0.059, 0.1, 0.03, 0.01),
            deem.Ellipse(0.0, 0.1205, 0.03, 0.01),
        ]
    )
    (found,) = [f for f in pair.check() if f.topic == "initial_overlap"]
    assert found.severity == "warning"
    assert "1 contact start" in found.message and "particles 0 and 1 by 0.001 m" in found.message
    inside = scene(particles=[deem.Ellipse(0.0, 0.1, 0.03, 0.01), deem.Disk(0.001, 0.1, r=0.002)])
    messages = [f.message for f in inside.check() if f.severity == "error"]
    assert any("wholly inside" in m and "particles 0 and 1" in m for m in messages)


def test_outside_walls_preloads_and_free_particles():
    behind = scene(particles=[deem.Disk(0.0, -0.02, r=0.01)])
    assert topics(behind)["outside_walls"] == "error"
    loose = scene(preloads=[deem.Preload(0, 0, (0.1, 0.0), wall=True)])
    assert topics(loose)["preload"] == "warning"
    held = scene(
        particles=[deem.Disk(0.0, 0.00999, r=0.01)],
        preloads=[deem.Preload(0, 0, (0.1, 0.0), wall=True)],
    )
    assert "preload" not in topics(held)
    fixed = scene(particles=[deem.Disk(0.0, 0.011, r=0.01, bonded=True)])
    assert topics(fixed)["free_particles"] == "warning"


def test_findings_come_errors_first_and_read_well():
    s = scene(particles=[deem.Disk(0.0, -0.02, r=0.01)], dt=1.0)
    found = s.check()
    assert [f.severity for f in found] == sorted(
        (f.severity for f in found), key=checks.SEVERITIES.index
    )
    assert str(found[0]).startswith("error: ")


@settings(max_examples=30, deadline=None)
@given(runnable_scenes())
def test_runnable_scenes_pass_the_check(s):
    assert not [f for f in s.check() if f.severity == "error"]
