"""The scene: `Scene`, everything a run starts from, with its edits (`Scene.replace`,
`rezero`, `remove`, `bond`), its flat dict for the kernel (`Scene.to_flat`), its plain
data for scene files (`scene_to_dict`, `scene_from_dict`), and `Preload`, a contact
that starts loaded.

Every check happens in ``__post_init__`` and raises ``ValueError`` or ``TypeError``
naming the field and the value, worded as the Rust kernel words it. SI units, per unit
thickness (docs/design.md section 1). The scene check of docs/design.md section 5 lives
in `deem.checks`, the file formats in `deem.files`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from os import PathLike
from typing import Any, overload

import numpy as np

from deem import _core, checks, reprs
from deem import walls as moving_walls
from deem._formats import read_file, write_file
from deem._validate import (
    CONTACT_METHODS,
    DASHPOTS,
    MAX_LENGTH,
    array,
    contact_method,
    context,
    dashpot,
    flag,
    index,
    pair,
    positive,
    real,
    required,
    sequence_of,
    table,
)
from deem.checks import Finding
from deem.columns import Grains, first_index
from deem.excitation import (
    EXCITATIONS,
    Accelerogram,
    Excitation,
    GrowingSine,
    HalfSinePulse,
    NoExcitation,
    Sine,
    excitation_from_dict,
    excitation_to_dict,
)
from deem.fluid import Fluid
from deem.material import (
    Material,
    hertz_rows,
    mass_and_inertia,
    materials_from_flat,
    mix_rows,
    rolling_rows,
)
from deem.periodic import Periodic, Tilt
from deem.plan import RunPlan
from deem.shapes import Disk, Ellipse, Particle, Shape, Wall
from deem.walls import SERVO_KEYS, Servo

__all__ = [
    "CONTACT_METHODS",
    "DASHPOTS",
    "CONTINUATION_KEYS",
    "ENERGY_CONTINUATION_KEYS",
    "MAX_LENGTH",
    "Accelerogram",
    "Disk",
    "Ellipse",
    "Excitation",
    "Grains",
    "GrowingSine",
    "HalfSinePulse",
    "Material",
    "NoExcitation",
    "Particle",
    "Periodic",
    "Preload",
    "Preloads",
    "Scene",
    "Shape",
    "Sine",
    "Tilt",
    "Wall",
    "excitation_from_flat",
    "mass_and_inertia",
    "mix_rows",
    "scene_from_dict",
    "scene_to_dict",
]

excitation_from_flat = excitation_from_dict
"""The former name of `deem.excitation.excitation_from_dict`, kept as an alias."""


@dataclass(frozen=True)
class Preload:
    """A contact that starts loaded: its tangential spring already exerts the force
    ``spring``.

    This is how a grain placed at its rest state, or a pile carried over from a
    settling run, keeps the friction forces that hold it (docs/design.md section 3).

    Args:
        i: the first particle (index into ``scene.particles``).
        j: the second particle (``j > i``), or with ``wall=True`` the index of a wall.
        spring: the tangential spring force [N] the contact exerts on particle ``i``, a
            world-frame vector (the kernel's ``history_spring``, docs/core-interface.md;
            the kernel keeps it as a scalar along the contact's tangent).
        wall: whether ``j`` names a wall.
    """

    i: int
    j: int
    spring: tuple[float, float]
    wall: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "i", index("preload", "i", self.i))
        object.__setattr__(self, "j", index("preload", "j", self.j))
        object.__setattr__(self, "spring", pair("preload", "spring", self.spring))
        object.__setattr__(self, "wall", flag("preload", "wall", self.wall))
        if not self.wall and self.j <= self.i:
            raise ValueError(f"preload.j must be > preload.i = {self.i}, got {self.j}")


class Preloads(Sequence[Preload]):
    """Preloaded contacts as columns (``scene.preloads`` of a scene from the kernel):
    ``i``, ``j`` (a particle, or with ``wall`` a wall), ``spring`` [k, 2], ``wall``;
    ``preloads[k]`` makes the `deem.Preload` of row ``k``."""

    __slots__ = ("i", "j", "spring", "wall")

    i: np.ndarray
    j: np.ndarray
    spring: np.ndarray
    wall: np.ndarray

    def __init__(self, i: object, j: object, spring: object, wall: object = False) -> None:
        i = _preload_column("i", i, None, np.int64)
        k = i.shape[0]
        j = _preload_column("j", j, k, np.int64)
        wall = _preload_column("wall", wall, k, np.bool_)
        spring = np.array(spring, dtype=np.float64)
        if spring.shape != (k, 2):
            raise ValueError(f"preloads.spring must have shape [{k}, 2], got {list(spring.shape)}")
        for name, values in (("i", i), ("j", j)):
            q = first_index(values < 0)
            if q is not None:
                raise ValueError(f"preloads.{name}[{q}] must be >= 0, got {values[q]}")
        q = first_index(~np.isfinite(spring).all(axis=1))
        if q is not None:
            raise ValueError(f"preloads.spring[{q}] must be finite, got {spring[q].tolist()}")
        q = first_index(~wall & (j <= i))
        if q is not None:
            raise ValueError(f"preloads.j[{q}] must be > preloads.i[{q}] = {i[q]}, got {j[q]}")
        for name, value in (("i", i), ("j", j), ("spring", spring), ("wall", wall)):
            value.flags.writeable = False
            object.__setattr__(self, name, value)

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError(f"Preloads are immutable: cannot set {name}")

    @classmethod
    def of(cls, preloads: Sequence[Preload]) -> Preloads:
        """The columns of a sequence of `deem.Preload`."""
        if isinstance(preloads, Preloads):
            return preloads
        k = len(preloads)
        return cls(
            [p.i for p in preloads],
            [p.j for p in preloads],
            np.array([p.spring for p in preloads], dtype=np.float64).reshape(k, 2),
            np.array([p.wall for p in preloads], dtype=np.bool_),
        )

    @classmethod
    def from_flat(cls, flat: dict[str, Any]) -> Preloads:
        """The history of a flat scene dict (``history_j >= n``: wall ``j - n``)."""
        n = np.asarray(flat["shape"]).shape[0]
        j = np.asarray(flat["history_j"], dtype=np.int64)
        wall = j >= n
        return cls(
            np.asarray(flat["history_i"], dtype=np.int64),
            np.where(wall, j - n, j),
            np.asarray(flat["history_spring"], dtype=np.float64).reshape(-1, 2),
            wall,
        )

    def checked(self, n: int, walls: int, bonded: np.ndarray) -> Preloads:
        """These contacts checked against a scene of ``n`` particles (``bonded`` [n])
        and ``walls`` walls, sorted in the kernel's order (by ``i``, then by ``j`` with
        walls after the particles); an error names the first bad one as the scene gives
        it (``scene.preloads[k]``)."""
        i, j, wall = self.i, self.j, self.wall
        limit = np.where(wall, walls, n)
        key = np.where(wall, n + j, j)
        order = np.lexsort((key, i))
        repeat = np.zeros(len(self), dtype=bool)
        if len(self):
            same = (i[order][1:] == i[order][:-1]) & (key[order][1:] == key[order][:-1])
            repeat[order[1:][same]] = True
        inside = (i < n) & (j < limit)
        other = np.where(wall | ~inside, True, bonded[np.minimum(j, max(n - 1, 0))])
        both = inside & bonded[np.minimum(i, max(n - 1, 0))] & other
        bad = first_index(~inside | repeat | both)
        if bad is not None:
            p, what = self[bad], "walls" if wall[bad] else "particles"
            where = f"scene.preloads[{bad}]"
            if p.i >= n:
                raise ValueError(f"{where}.i must be < {n} particles, got {p.i}")
            if p.j >= limit[bad]:
                raise ValueError(f"{where}.j must be < {limit[bad]} {what}, got {p.j}")
            if repeat[bad]:
                raise ValueError(f"{where} repeats the contact ({p.i}, {p.j})")
            far = f"wall {p.j}" if p.wall else f"bonded particle {p.j}"
            raise ValueError(
                f"{where} joins bonded particle {p.i} to {far}, a pair the kernel never tests"
            )
        if np.array_equal(order, np.arange(len(self))):
            return self
        return self.take(order)

    def take(self, keep: np.ndarray) -> Preloads:
        """The contacts ``keep`` (indices or a mask), in that order."""
        return Preloads(self.i[keep], self.j[keep], self.spring[keep], self.wall[keep])

    def flat_columns(self, n: int) -> dict[str, np.ndarray]:
        """The history columns of the flat dict for a scene of ``n`` particles."""
        return {
            "history_i": self.i.astype(np.uint32),
            "history_j": np.where(self.wall, n + self.j, self.j).astype(np.uint32),
            "history_spring": self.spring.copy(),
        }

    def __len__(self) -> int:
        return self.i.shape[0]

    @overload
    def __getitem__(self, k: int) -> Preload: ...

    @overload
    def __getitem__(self, k: slice) -> Preloads: ...

    def __getitem__(self, k: int | slice) -> Preload | Preloads:
        if isinstance(k, slice):
            return self.take(np.arange(len(self))[k])
        return Preload(
            int(self.i[k]), int(self.j[k]), tuple(self.spring[k].tolist()), bool(self.wall[k])
        )

    def __iter__(self) -> Iterator[Preload]:
        springs = self.spring.tolist()
        for i, j, s, w in zip(self.i.tolist(), self.j.tolist(), springs, self.wall.tolist()):
            yield Preload(i, j, tuple(s), w)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Sequence) or isinstance(other, str | bytes):
            return NotImplemented
        if not isinstance(other, Preloads) and not all(isinstance(p, Preload) for p in other):
            return False
        theirs = Preloads.of(other)
        return len(self) == len(theirs) and all(
            np.array_equal(getattr(self, name), getattr(theirs, name))
            for name in ("i", "j", "spring", "wall")
        )

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"Preloads({len(self)} contacts, {int(self.wall.sum())} with walls)"


def _preload_column(name: str, value: object, k: int | None, dtype: type) -> np.ndarray:
    raw = np.asarray(value)
    if dtype is np.int64 and raw.size and not np.issubdtype(raw.dtype, np.integer):
        raise TypeError(f"preloads.{name} must hold integers, got {raw.dtype} values")
    if dtype is np.bool_ and raw.dtype != np.bool_:
        raise TypeError(f"preloads.{name} must hold bools, got {raw.dtype} values")
    if raw.ndim == 0 and k is not None:
        raw = np.full(k, raw)
    if raw.ndim != 1 or (k is not None and raw.shape[0] != k):
        raise ValueError(
            f"preloads.{name} must have shape [{'k' if k is None else k}], got {list(raw.shape)}"
        )
    return np.array(raw, dtype=dtype)


#: The keys of the kernel's exact continuation state (``_core.CONTINUATION_KEYS``, in its
#: order; docs/core-interface.md), with the dtype and the columns of each (0: one
#: dimension, None: a scalar).
CONTINUATION_KEYS: dict[str, tuple[type, int | None]] = {
    "time_origin": (float, None),
    "step_origin": (int, None),
    "acceleration": (np.float64, 2),
    "angular_acceleration": (np.float64, 0),
    "history_tangential": (np.float64, 0),
    "history_normal": (np.float64, 2),
    "history_point": (np.float64, 2),
    "history_chord": (np.float64, 4),
    "history_sliding": (np.bool_, 0),
}

#: The keys a continuation adds when the scene accounts for energy
#: (``_core.ENERGY_CONTINUATION_KEYS``; docs/core-interface.md): the totals so far and,
#: per preload, the overlap and the normal and tangential forces at the last step.
ENERGY_CONTINUATION_KEYS: dict[str, tuple[type, int | None]] = {
    "energy_totals": (np.float64, 0),
    "history_energy": (np.float64, 3),
}

#: The continuation's key of a periodic scene only (the positions of the broadphase's
#: last build, ``periodic_built_at`` [n, 2]): required there, refused elsewhere.
PERIODIC_CONTINUATION_KEY: str = _core.PERIODIC_CONTINUATION_KEY


#: Continuation keys the kernel gives only for some scenes: ``history_rolling`` [k], each
#: history pair's rolling spring torque on ``i`` [N m], for a scene with rolling resistance;
#: ``history_energy_hertz`` [k, 2], each history pair's normal spring energy [J/m] and
#: tangential stiffness [N/m] at the last step, for a Hertz-Mindlin scene with energy;
#: ``history_energy_rolling`` [k, 2], each history pair's rolling torque [N m] and
#: stiffness ``kr`` [N m/rad] at the last step, for a scene with rolling resistance and
#: energy; ``history_force`` [k, 2], each history pair's force on ``j`` at the last step
#: [N], for a scene whose dashpot is not the default (`Scene.dashpot`);
#: ``energy_totals_liquid`` [2], the liquid's work and the drag's dissipation so far
#: [J/m], for a scene under a liquid with energy (required there).
OPTIONAL_CONTINUATION_KEYS: dict[str, tuple[type, int | None]] = {
    "history_rolling": (np.float64, 0),
    "history_energy_hertz": (np.float64, 2),
    "history_energy_rolling": (np.float64, 2),
    "history_force": (np.float64, 2),
    "energy_totals_liquid": (np.float64, 0),
}


def _continuation(value: object) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise TypeError(f"scene.continuation must be a dict, got {value!r}")
    keys = {**CONTINUATION_KEYS, **ENERGY_CONTINUATION_KEYS, **OPTIONAL_CONTINUATION_KEYS}
    # With moving walls it also holds the grains' force on each wall (`deem.walls`), in
    # a periodic scene the positions of the last build.
    extra = {"wall_force", PERIODIC_CONTINUATION_KEY, *OPTIONAL_CONTINUATION_KEYS}
    if set(value) - extra not in (
        set(CONTINUATION_KEYS),
        set(CONTINUATION_KEYS) | set(ENERGY_CONTINUATION_KEYS),
    ):
        raise ValueError(
            f"scene.continuation must have the keys {', '.join(CONTINUATION_KEYS)}, "
            f"and with energy {', '.join(ENERGY_CONTINUATION_KEYS)}, "
            f"got {', '.join(map(str, value))}"
        )
    out: dict[str, Any] = {}
    if "wall_force" in value:
        out["wall_force"] = np.array(value["wall_force"], dtype=np.float64).reshape(-1, 2)
    if PERIODIC_CONTINUATION_KEY in value:
        at = np.array(value[PERIODIC_CONTINUATION_KEY], dtype=np.float64)
        out[PERIODIC_CONTINUATION_KEY] = at.reshape(-1, 2)
    for key, (kind, cols) in keys.items():
        if key not in value:
            continue
        if cols is None:
            out[key] = (real if kind is float else index)("scene.continuation", key, value[key])
        else:
            arr = np.array(value[key], dtype=kind)
            out[key] = arr.reshape(-1, cols) if cols else arr.reshape(-1)
    return out


@dataclass(frozen=True, kw_only=True, eq=False)
class Scene:
    """Everything a run starts from: grains, walls, materials, gravity, shaking, step.

    Args:
        particles: the grains (`Ellipse`, `Disk`), at least one, or `Grains`, the same
            held as arrays (`from_arrays`, `from_frame`; a scene from the kernel,
            `from_flat`, keeps them so).
        material: the material of every grain and wall that names none of its own.
        dt: time step [s].
        walls: straight walls (`Wall`).
        gravity: [m/s^2], default (0, -9.81).
        excitation: the base acceleration (default `NoExcitation`).
        preloads: contacts that start with a loaded tangential spring (`Preload`, or
            `Preloads` for the same as arrays), kept sorted in the kernel's order (by
            ``i``, then ``j``, walls last).
        time: the excitation clock at the first step [s] (default 0).
        step: the step counter at the first step (default 0).
        reference_position: [n, 2] positions displacements are measured from
            (default: the particles' positions).
        reference_angle: [n] angles rotations are measured from (default: their angles).
        continuation: the kernel's exact state beyond the above (accelerations, the clock's
            origin, each preload's contact normal, point and chord; `CONTINUATION_KEYS`,
            docs/core-interface.md), so that a run continues bit for bit; None (the
            default) recomputes them from the state.
        contact_method: how pairs of two ellipses (or an ellipse and a disk) are solved,
            ``"chord"`` (the paper's, the default) or ``"perram-wertheim"``
            (`CONTACT_METHODS`, docs/geometry.md).
        energy: account for energy (docs/visualisation.md, "Energy"): the run records
            the base's work, the elastic energy of the normal and tangential springs and
            what the dashpots and friction dissipate (`deem.tables.ENERGY`,
            `deem.measure.energy_balance`). Off (the default) the step does nothing for it.
        periodic: a box periodic along x (`Periodic`, docs/slope.md); None (the
            default): the plane is open.
        tilt: gravity turning slowly (`Tilt`, the tilting table); None (the default):
            gravity is fixed.
        fluid: the liquid the grains are in (`deem.Fluid`); None (the default): dry,
            and the step does exactly what it did before liquids existed.
        dashpot: the velocity the contact dashpots read (`DASHPOTS`, docs/design.md,
            "The dashpot in the step"): ``"predicted"`` (the default) the end-of-step
            velocity predicted from the start of the step, stable to
            ``2 (sqrt(1 + 4 zeta^2) - 2 zeta) / omega``; ``"implicit"`` each contact's
            own force at the end of the step, its dashpot implicitly, stable to ``2 /
            omega`` at any damping ratio.

    A scene carried over from a run (`deem.Simulation.state`) holds the clock, the
    references, the contact history and the continuation; `rezero` starts a new
    experiment from it, and `remove`, `bond` and `replace` edit it (an edit drops the
    continuation: it describes the unedited state).

    >>> scene = Scene(particles=[Disk(0.0, 0.01, r=0.01)], walls=[Wall()],
    ...               material=Material.konagai1996(), dt=1e-4)
    >>> scene.to_flat()["position"]
    array([[0.  , 0.01]])
    """

    particles: tuple[Particle, ...]
    material: Material
    dt: float
    walls: tuple[Wall, ...] = ()
    gravity: tuple[float, float] = (0.0, -9.81)
    excitation: Excitation = field(default_factory=NoExcitation)
    preloads: tuple[Preload, ...] = ()
    time: float = 0.0
    step: int = 0
    reference_position: np.ndarray | None = None
    reference_angle: np.ndarray | None = None
    continuation: dict[str, Any] | None = None
    contact_method: str = "chord"
    energy: bool = False
    periodic: Periodic | None = None
    tilt: Tilt | None = None
    fluid: Fluid | None = None
    dashpot: str = DASHPOTS[0]

    def __post_init__(self) -> None:
        if not isinstance(self.material, Material):
            raise TypeError(f"scene.material must be a Material, got {self.material!r}")
        if isinstance(self.particles, Grains):
            particles = self.particles.normalised(self.material)
            bonded = particles.bonded
        else:
            particles = sequence_of(
                "scene", "particles", self.particles, (Ellipse, Disk), "an Ellipse or a Disk"
            )
            bonded = np.array([p.bonded for p in particles], dtype=np.bool_)
        if not particles:
            raise ValueError("scene.particles must not be empty, got 0 particles")
        # A grain that names the scene's own material is the same as one naming none.
        if not isinstance(particles, Grains):
            particles = tuple(
                dataclasses.replace(p, material=None) if p.material == self.material else p
                for p in particles
            )
        walls = tuple(
            dataclasses.replace(w, material=None) if w.material == self.material else w
            for w in sequence_of("scene", "walls", self.walls, Wall, "a Wall")
        )
        object.__setattr__(self, "particles", particles)
        object.__setattr__(self, "walls", walls)
        object.__setattr__(self, "dt", positive("scene", "dt", self.dt))
        object.__setattr__(self, "gravity", pair("scene", "gravity", self.gravity))
        if not isinstance(self.excitation, tuple(EXCITATIONS.values())):
            raise TypeError(f"scene.excitation must be an excitation, got {self.excitation!r}")
        object.__setattr__(self, "time", real("scene", "time", self.time))
        object.__setattr__(self, "step", index("scene", "step", self.step))
        n = len(particles)
        for name, shape in (("reference_position", (n, 2)), ("reference_angle", (n,))):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, array("scene", name, getattr(self, name), shape))
        if isinstance(self.preloads, Preloads):
            preloads = self.preloads.checked(n, len(walls), bonded)
        else:
            given = sequence_of("scene", "preloads", self.preloads, Preload, "a Preload")
            # Checked and sorted in the kernel's order as columns, kept as dataclasses.
            preloads = tuple(Preloads.of(given).checked(n, len(walls), bonded))
        object.__setattr__(self, "preloads", preloads)
        if self.continuation is not None:
            object.__setattr__(self, "continuation", _continuation(self.continuation))
        contact_method("scene.contact_method", self.contact_method)
        dashpot("scene.dashpot", self.dashpot)
        object.__setattr__(self, "energy", flag("scene", "energy", self.energy))
        given = self.continuation is not None and "energy_totals" in self.continuation
        if self.continuation is not None and given != self.energy:
            raise ValueError(
                f"scene.continuation {'has' if given else 'lacks'} the energy accounting's "
                f"keys but scene.energy is {self.energy}: the continued run "
                f"{'accounted' if given else 'did not account'} for energy"
            )
        for name, kind in (("periodic", Periodic), ("tilt", Tilt)):
            value = getattr(self, name)
            if value is not None and not isinstance(value, kind):
                raise TypeError(f"scene.{name} must be a {kind.__name__} or None, got {value!r}")
        if self.continuation is not None and (self.periodic is None) == (
            PERIODIC_CONTINUATION_KEY in self.continuation
        ):
            rule = "must have" if self.periodic is not None else "must not have"
            raise ValueError(
                f"scene.continuation {rule} the key {PERIODIC_CONTINUATION_KEY} in a "
                f"{'periodic' if self.periodic is not None else 'non-periodic'} scene"
            )
        if self.fluid is not None and not isinstance(self.fluid, Fluid):
            raise TypeError(f"scene.fluid must be a deem.Fluid or None, got {self.fluid!r}")

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Scene):
            return NotImplemented
        for f in dataclasses.fields(self):
            mine, theirs = getattr(self, f.name), getattr(other, f.name)
            if isinstance(mine, dict) or isinstance(theirs, dict):
                if mine is None or theirs is None or mine.keys() != theirs.keys():
                    return False
                if not all(np.array_equal(mine[k], theirs[k]) for k in mine):
                    return False
            elif isinstance(mine, np.ndarray) or isinstance(theirs, np.ndarray):
                if mine is None or theirs is None or not np.array_equal(mine, theirs):
                    return False
            elif mine != theirs:
                return False
        return True

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        """The grains and walls counted, the step, the shaking and the check's findings
        (`deem.reprs`)."""
        return reprs.scene_text(self)

    def _repr_html_(self) -> str:
        """`__repr__` as a table, for notebooks."""
        return reprs.scene_html(self)

    # --- the kernel's flat dict ----------------------------------------------------

    def to_flat(self) -> dict[str, Any]:
        """The flat dict of numpy arrays of docs/core-interface.md, the kernel's input.

        Row 0 of ``materials`` is the scene's material; the others follow in order of
        first use by a particle, then by a wall.
        """
        materials = [self.material]
        rows: dict[Material, int] = {self.material: 0}

        def row(material: Material | None) -> int:
            if material is None:
                return 0
            if material not in rows:
                rows[material] = len(materials)
                materials.append(material)
            return rows[material]

        n, w = len(self.particles), len(self.walls)
        flat: dict[str, Any] = {
            **Grains.of(self.particles).flat_columns(row),
            "wall_point": np.array([wl.point for wl in self.walls], dtype=np.float64).reshape(w, 2),
            "wall_normal": np.array([wl.normal for wl in self.walls], dtype=np.float64).reshape(
                w, 2
            ),
            "wall_material": np.array([row(wl.material) for wl in self.walls], dtype=np.uint32),
        }
        flat["materials"] = np.array([m.row() for m in materials], dtype=np.float64)
        rolling = rolling_rows(materials)
        if rolling is not None:
            flat["material_rolling"] = rolling
        hertz = hertz_rows(materials)
        if hertz is not None:
            flat["material_hertz"] = hertz
        flat["gravity"] = np.array(self.gravity, dtype=np.float64)
        flat["dt"] = self.dt
        flat["excitation"] = excitation_to_dict(self.excitation)
        flat.update(Preloads.of(self.preloads).flat_columns(n))
        flat["time"] = self.time
        flat["step"] = self.step
        flat["contact_method"] = self.contact_method
        if self.energy:
            flat["energy"] = True
        if self.dashpot != DASHPOTS[0]:
            flat["dashpot"] = self.dashpot
        if self.reference_position is not None:
            flat["reference_position"] = np.array(self.reference_position)
        if self.reference_angle is not None:
            flat["reference_angle"] = np.array(self.reference_angle)
        flat.update(moving_walls.to_flat(self.walls))
        if self.continuation is not None:
            flat.update(self.continuation)
        if self.periodic is not None:
            flat["periodic"] = np.array([self.periodic.x0, self.periodic.length])
        if self.tilt is not None:
            flat["tilt"] = np.array([self.tilt.rate, self.tilt.start])
        if self.fluid is not None:
            flat["fluid"] = self.fluid.to_dict()
        return flat

    @classmethod
    def from_flat(cls, flat: dict[str, Any]) -> Scene:
        """The scene of a flat dict (the inverse of `to_flat`; `sim.state()` uses it), its
        grains and preloads kept as columns (`Grains`, `Preloads`)."""
        materials = materials_from_flat(flat)

        def material(row: int) -> Material | None:
            return None if row == 0 else materials[row]

        wall_points = np.asarray(flat["wall_point"]).reshape(-1, 2).tolist()
        walls = [
            Wall(point=tuple(p), normal=tuple(nrm), material=material(m), **drive)
            for p, nrm, m, drive in zip(
                wall_points,
                np.asarray(flat["wall_normal"]).reshape(-1, 2).tolist(),
                np.asarray(flat["wall_material"]).tolist(),
                moving_walls.from_flat(flat, len(wall_points)),
            )
        ]
        continuation = None
        if "time_origin" in flat:
            optional = (
                *ENERGY_CONTINUATION_KEYS,
                *OPTIONAL_CONTINUATION_KEYS,
                "wall_force",
                PERIODIC_CONTINUATION_KEY,
            )
            keys = [*CONTINUATION_KEYS, *optional]
            continuation = {key: flat[key] for key in keys if key in flat}
        periodic = tilt = None
        if "periodic" in flat:
            x0, length = np.asarray(flat["periodic"], dtype=np.float64).tolist()
            periodic = Periodic(length=length, x0=x0)
        if "tilt" in flat:
            rate, start = np.asarray(flat["tilt"], dtype=np.float64).tolist()
            tilt = Tilt(rate=rate, start=start)
        return cls(
            particles=Grains.from_flat(flat),
            material=materials[0],
            dt=float(flat["dt"]),
            walls=walls,
            gravity=tuple(np.asarray(flat["gravity"], dtype=np.float64).tolist()),
            excitation=excitation_from_dict(flat["excitation"]),
            preloads=Preloads.from_flat(flat),
            time=float(flat.get("time", 0.0)),
            step=int(flat.get("step", 0)),
            reference_position=flat.get("reference_position"),
            reference_angle=flat.get("reference_angle"),
            continuation=continuation,
            contact_method=flat.get("contact_method", "chord"),
            energy=bool(flat.get("energy", False)),
            periodic=periodic,
            tilt=tilt,
            fluid=Fluid.from_dict(flat["fluid"]) if flat.get("fluid") is not None else None,
            dashpot=flat.get("dashpot", DASHPOTS[0]),
        )

    @classmethod
    def from_arrays(
        cls, columns: Mapping[str, Any], *, materials: Sequence[Material] = (), **fields: Any
    ) -> Scene:
        """A scene whose grains are given as arrays, without a Python object per grain:
        ``columns`` holds the arguments of `Grains` (``x``, ``y``, then ``r``, or ``a``
        and ``b``, ...), ``materials`` the materials its ``material`` rows name, and
        ``fields`` the other fields of the scene (``material``, ``dt``, ``walls``, ...).

        >>> scene = Scene.from_arrays({"x": [0.0, 0.03], "y": [0.01, 0.01], "r": 0.01},
        ...                           material=Material.konagai1996(), dt=1e-4)
        >>> scene.particles
        Grains(2 disks, 0 ellipses)
        """
        return cls(particles=Grains(**columns, materials=materials), **fields)

    @classmethod
    def from_frame(cls, frame: Any, *, materials: Sequence[Material] = (), **fields: Any) -> Scene:
        """A scene whose grains are the rows of a polars DataFrame (`Grains.from_frame`:
        columns ``x``, ``y``, ``r`` or ``a``, ``b``, ...); other arguments as for
        `from_arrays`."""
        return cls(particles=Grains.from_frame(frame, materials), **fields)

    def to_frame(self) -> Any:
        """The grains as a polars DataFrame, one row per grain (`Grains.to_frame`)."""
        return Grains.of(self.particles).to_frame()

    # --- editing -------------------------------------------------------------------

    def replace(self, **changes: Any) -> Scene:
        """A copy with some fields changed, e.g. ``scene.replace(excitation=Sine(...))``.

        A new ``material`` applies to every grain and wall without one of their own.
        The continuation is dropped unless given (it describes the unedited state).
        """
        return dataclasses.replace(self, **{"continuation": None, **changes})

    def rezero(self) -> Scene:
        """The same state as the start of a new experiment: the clock at zero, and
        displacements, rotations and the static area measured from here."""
        return self.replace(time=0.0, step=0, reference_position=None, reference_angle=None)

    def _selected(self, which: Iterable[int] | Sequence[bool] | Callable[[Particle], bool]):
        n = len(self.particles)
        if callable(which):
            return np.array([bool(which(p)) for p in self.particles], dtype=bool)
        chosen = np.asarray(list(which))
        if chosen.dtype == np.bool_:
            if chosen.shape != (n,):
                raise ValueError(f"selection mask must have {n} entries, got {chosen.size}")
            return chosen
        if chosen.size and not np.issubdtype(chosen.dtype, np.integer):
            raise TypeError(f"selection must hold particle indices, got {chosen.dtype} values")
        mask = np.zeros(n, dtype=bool)
        if chosen.size:
            bad = chosen[(chosen < 0) | (chosen >= n)]
            if bad.size:
                raise ValueError(f"particle index must be in [0, {n}), got {int(bad[0])}")
            mask[chosen] = True
        return mask

    def remove(self, which: Iterable[int] | Sequence[bool] | Callable[[Particle], bool]) -> Scene:
        """A copy without some grains: given by indices, a boolean mask [n], or a
        predicate on the particle (e.g. ``lambda p: p.y > 0.25``). Their preloads go
        with them; the others keep theirs, renumbered."""
        drop = self._selected(which)
        keep = np.flatnonzero(~drop)
        new = np.full(len(self.particles), -1)
        new[keep] = np.arange(keep.size)
        table = Preloads.of(self.preloads)
        grain_j = np.where(table.wall, 0, table.j)
        kept = table.take(~drop[table.i] & (table.wall | ~drop[grain_j]))
        kept = Preloads(
            new[kept.i],
            np.where(kept.wall, kept.j, new[np.where(kept.wall, 0, kept.j)]),
            kept.spring,
            kept.wall,
        )
        refs = {
            name: None if getattr(self, name) is None else getattr(self, name)[keep]
            for name in ("reference_position", "reference_angle")
        }
        if isinstance(self.particles, Grains):
            particles: Sequence[Particle] = self.particles.take(keep)
        else:
            particles = [self.particles[k] for k in keep]
        preloads = kept if isinstance(self.preloads, Preloads) else tuple(kept)
        return self.replace(particles=particles, preloads=preloads, **refs)

    def bond(self, which: Iterable[int] | Sequence[bool] | Callable[[Particle], bool]) -> Scene:
        """A copy with some grains bonded to the base (selected as for `remove`): they
        keep their place, lose their velocity, and their preloads with walls and with
        other bonded grains (pairs the kernel never tests)."""
        chosen = self._selected(which)
        if isinstance(self.particles, Grains):
            g = self.particles
            particles: Sequence[Particle] = g.replace_columns(
                bonded=g.bonded | chosen,
                velocity=np.where(chosen[:, None], 0.0, g.velocity),
                omega=np.where(chosen, 0.0, g.omega),
            )
        else:
            particles = [
                dataclasses.replace(p, bonded=True, vx=0.0, vy=0.0, omega=0.0) if c else p
                for p, c in zip(self.particles, chosen)
            ]
        bonded = Grains.of(particles).bonded
        table = Preloads.of(self.preloads)
        loose = table.take(
            ~(bonded[table.i] & (table.wall | bonded[np.where(table.wall, 0, table.j)]))
        )
        preloads = loose if isinstance(self.preloads, Preloads) else tuple(loose)
        return self.replace(particles=particles, preloads=preloads)

    # --- checks and files ----------------------------------------------------------

    def check(self) -> list[Finding]:
        """The findings of docs/design.md section 5 (time step, frequencies, overlaps,
        walls), most severe first; see `deem.checks`."""
        return checks.check(self)

    def to_dict(self) -> dict[str, Any]:
        """The scene as plain data (the content of a scene file, `deem.files`)."""
        return scene_to_dict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Scene:
        """The scene of `to_dict` data; unknown keys are refused, naming the key."""
        return scene_from_dict(data)

    def save(self, path: str | PathLike[str]) -> None:
        """Write the scene to ``path``: TOML for ``.toml``, JSON for ``.json``. The file
        is written to a temporary name and renamed, so a crash leaves the old one."""
        write_file(path, scene_to_dict(self))

    @classmethod
    def load(cls, path: str | PathLike[str]) -> Scene:
        """Read a scene file written by `save` (or by hand; see `deem.files`); its
        ``[run]`` table, if any, is checked (`deem.RunPlan`) and left out."""
        data = read_file(path)
        with context(str(path)):
            if "run" in data:
                RunPlan.from_dict(data.pop("run"))
            return scene_from_dict(data)


# --- the scene as plain data (a scene file's content, `deem.files`) ----------------

_MATERIAL_KEYS = tuple(f.name for f in dataclasses.fields(Material))
_MOTION_DEFAULTS = {"angle": 0.0, "vx": 0.0, "vy": 0.0, "omega": 0.0, "bonded": False}
_SHAPE_KEYS = {"ellipse": ("x", "y", "a", "b"), "disk": ("x", "y", "r")}
_OPTIONAL_KEYS = (
    "gravity",
    "time",
    "step",
    "contact_method",
    "energy",
    "reference_position",
    "reference_angle",
    "continuation",
    "periodic",
    "tilt",
    "fluid",
    "dashpot",
)
_SCENE_KEYS = (
    "dt",
    "material",
    "materials",
    "excitation",
    "walls",
    "particles",
    "preloads",
    *_OPTIONAL_KEYS,
)


def _material_dict(material: Material) -> dict[str, float]:
    # The options with defaults (the rolling resistance) are left out at their defaults.
    fields = dataclasses.fields(Material)
    return {
        f.name: getattr(material, f.name)
        for f in fields
        if f.default is dataclasses.MISSING or getattr(material, f.name) != f.default
    }


def scene_to_dict(scene: Scene) -> dict[str, Any]:
    """``scene`` as plain data (lists, floats, strings), defaults left out."""
    names: dict[Material, str] = {}

    def name(material: Material | None) -> str | None:
        if material is None:
            return None
        return names.setdefault(material, f"material_{len(names) + 1}")

    def grain(p: Ellipse | Disk) -> dict[str, Any]:
        shape = "ellipse" if isinstance(p, Ellipse) else "disk"
        data: dict[str, Any] = {"shape": shape}
        data.update({key: getattr(p, key) for key in _SHAPE_KEYS[shape]})
        data.update({k: getattr(p, k) for k, v in _MOTION_DEFAULTS.items() if getattr(p, k) != v})
        if p.material is not None:
            data["material"] = name(p.material)
        return data

    def wall(w: Wall) -> dict[str, Any]:
        data: dict[str, Any] = {"point": list(w.point), "normal": list(w.normal)}
        if w.material is not None:
            data["material"] = name(w.material)
        if w.velocity != (0.0, 0.0):
            data["velocity"] = list(w.velocity)
        if w.servo is not None:
            servo = dataclasses.asdict(w.servo)
            if isinstance(w.servo.width, tuple):
                servo["width"] = list(w.servo.width)
            data["servo"] = servo
        return data

    data: dict[str, Any] = {"dt": scene.dt, "gravity": list(scene.gravity)}
    if scene.time != 0.0:
        data["time"] = scene.time
    if scene.step != 0:
        data["step"] = scene.step
    if scene.contact_method != "chord":
        data["contact_method"] = scene.contact_method
    if scene.energy:
        data["energy"] = True
    if scene.dashpot != DASHPOTS[0]:
        data["dashpot"] = scene.dashpot
    data["material"] = _material_dict(scene.material)
    particles = [grain(p) for p in scene.particles]
    walls = [wall(w) for w in scene.walls]
    if names:
        data["materials"] = {label: _material_dict(m) for m, label in names.items()}
    if not isinstance(scene.excitation, NoExcitation):
        data["excitation"] = excitation_to_dict(scene.excitation, plain=True)
    if walls:
        data["walls"] = walls
    data["particles"] = particles
    if scene.preloads:
        data["preloads"] = [
            {"i": p.i, "j": p.j, "spring": list(p.spring), **({"wall": True} if p.wall else {})}
            for p in scene.preloads
        ]
    for key in ("reference_position", "reference_angle"):
        if getattr(scene, key) is not None:
            data[key] = getattr(scene, key).tolist()
    for key in ("periodic", "tilt"):
        if getattr(scene, key) is not None:
            data[key] = dataclasses.asdict(getattr(scene, key))
    if scene.continuation is not None:
        data["continuation"] = {
            key: value.tolist() if isinstance(value, np.ndarray) else value
            for key, value in scene.continuation.items()
        }
    if scene.fluid is not None:
        data["fluid"] = scene.fluid.to_dict()
    return data


# --- dict -> scene -----------------------------------------------------------------


def _material_from(where: str, data: object) -> Material:
    values = table(where, data, _MATERIAL_KEYS)
    fields = dataclasses.fields(Material)
    required(where, values, tuple(f.name for f in fields if f.default is dataclasses.MISSING))
    with context(where):
        return Material(**values)


def scene_from_dict(data: object) -> Scene:
    """The `Scene` of `scene_to_dict` data; unknown keys are refused, naming the key."""
    top = table("", data, _SCENE_KEYS)
    required("", top, ("dt", "material", "particles"))
    default = _material_from("material", top["material"])
    named_tables = top.get("materials", {})
    if not isinstance(named_tables, dict):
        raise TypeError(f"materials must be a table of named materials, got {named_tables!r}")
    named = {
        label: _material_from(f"materials.{label}", entry) for label, entry in named_tables.items()
    }

    def material(where: str, values: dict[str, Any]) -> Material | None:
        if "material" not in values:
            return None
        label = values.pop("material")
        if label not in named:
            known = ", ".join(named) or "none defined"
            raise ValueError(f"{where}.material names no [materials] entry: {label!r} ({known})")
        return named[label]

    particles = []
    for k, raw in enumerate(_list("particles", top["particles"])):
        where = f"particles[{k}]"
        shape = raw.get("shape") if isinstance(raw, dict) else None
        if shape not in _SHAPE_KEYS:
            raise ValueError(f"{where}.shape must be 'ellipse' or 'disk', got {shape!r}")
        keys = ("shape", *_SHAPE_KEYS[shape], *_MOTION_DEFAULTS, "material")
        values = table(where, raw, keys)
        required(where, values, _SHAPE_KEYS[shape])
        del values["shape"]
        mat = material(where, values)
        with context(where):
            particles.append((Ellipse if shape == "ellipse" else Disk)(**values, material=mat))
    walls = []
    for k, raw in enumerate(_list("walls", top.get("walls", []))):
        where = f"walls[{k}]"
        values = table(where, raw, ("point", "normal", "material", "velocity", "servo"))
        mat = material(where, values)
        if "servo" in values:
            servo = table(f"{where}.servo", values["servo"], SERVO_KEYS)
            if isinstance(servo.get("width"), list):
                servo["width"] = tuple(servo["width"])
            with context(f"{where}.servo"):
                values["servo"] = Servo(**servo)
        if "velocity" in values:
            values["velocity"] = tuple(values["velocity"])
        with context(where):
            walls.append(Wall(**values, material=mat))
    preloads = []
    for k, raw in enumerate(_list("preloads", top.get("preloads", []))):
        where = f"preloads[{k}]"
        values = table(where, raw, ("i", "j", "spring", "wall"))
        required(where, values, ("i", "j", "spring"))
        with context(where):
            preloads.append(Preload(**values))
    extra = {key: top[key] for key in _OPTIONAL_KEYS if key in top}
    for key, kind in (("periodic", Periodic), ("tilt", Tilt)):
        if key in extra:
            fields = tuple(f.name for f in dataclasses.fields(kind))
            with context(key):
                extra[key] = kind(**table(key, extra[key], fields))
    if "excitation" in top:
        extra["excitation"] = excitation_from_dict(top["excitation"])
    if "fluid" in top:
        extra["fluid"] = Fluid.from_dict(top["fluid"])
    with context("scene"):
        return Scene(
            particles=particles,
            material=default,
            dt=top["dt"],
            walls=walls,
            preloads=preloads,
            **extra,
        )


def _list(where: str, value: object) -> list[Any]:
    if not isinstance(value, list):
        raise TypeError(f"{where} must be an array of tables, got {value!r}")
    return value
