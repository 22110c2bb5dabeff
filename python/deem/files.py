"""Scene files: a `Scene` as plain data, written as TOML or JSON.

The layout (TOML shown; JSON holds the same keys)::

    dt = 1e-4                      # time step [s]
    gravity = [0.0, -9.81]         # [m/s^2], optional
    time = 0.0                     # optional: the excitation clock at the first step [s]
    step = 0                       # optional: the step counter at the first step
    contact_method = "chord"       # optional: or "perram-wertheim" (docs/geometry.md)

    [material]                     # every grain and wall without a material of its own
    density = 2.0e4                # [kg/m^2]; then normal_stiffness, tangential_stiffness,
    ...                            # normal_damping, tangential_damping, friction

    [materials.rubber]             # optional named materials, used by name below
    ...

    [excitation]                   # optional (default none)
    kind = "growing_sine"          # none | growing_sine | sine | half_sine | record
    rate = 1.97                    # and the other fields of that dataclass
    frequency = 4.0
    direction = [1.0, 0.0]

    [[walls]]
    point = [0.0, 0.0]
    normal = [0.0, 1.0]
    material = "rubber"            # optional

    [[particles]]
    shape = "ellipse"              # or "disk" with r instead of a, b
    x = 0.0
    y = 0.0101
    a = 0.015
    b = 0.010                      # optional: angle, vx, vy, omega, bonded, material

    [[preloads]]                   # optional: contacts starting with a loaded spring
    i = 0
    j = 0
    wall = true
    spring = [-1.2, 0.0]           # [N]

    [run]                          # optional, read by `deem run`: seconds
    duration = 5.0
    record_every = 0.01
    particles_every = 0.1

plus, in scenes carried over from a run, ``reference_position`` and ``reference_angle``.
Keys equal to their default are left out when writing. Unknown keys are refused with
the key's name; values go through the dataclasses' own checks.
"""

from __future__ import annotations

import dataclasses
import json
import os
import tomllib
from collections.abc import Callable
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import tomli_w

from deem.scenario import (
    _EXCITATIONS,
    Accelerogram,
    Disk,
    Ellipse,
    Material,
    NoExcitation,
    Preload,
    Scene,
    Wall,
    _positive,
    excitation_from_flat,
)

_MATERIAL_KEYS = tuple(f.name for f in dataclasses.fields(Material))
_MOTION_DEFAULTS = {"angle": 0.0, "vx": 0.0, "vy": 0.0, "omega": 0.0, "bonded": False}
_SHAPE_KEYS = {"ellipse": ("x", "y", "a", "b"), "disk": ("x", "y", "r")}
_SCENE_KEYS = (
    "dt",
    "gravity",
    "time",
    "step",
    "contact_method",
    "material",
    "materials",
    "excitation",
    "walls",
    "particles",
    "preloads",
    "reference_position",
    "reference_angle",
    "continuation",
)


@dataclass(frozen=True)
class RunPlan:
    """How long `deem run` runs a scene file and how often it records, in seconds.

    Args:
        duration: simulated time to run [s], > 0.
        record_every: period of the step records [s], > 0.
        particles_every: period of the per-particle snapshots [s]; None for none.
    """

    duration: float
    record_every: float
    particles_every: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "duration", _positive("run", "duration", self.duration))
        object.__setattr__(
            self, "record_every", _positive("run", "record_every", self.record_every)
        )
        if self.particles_every is not None:
            value = _positive("run", "particles_every", self.particles_every)
            object.__setattr__(self, "particles_every", value)

    @classmethod
    def from_dict(cls, data: object) -> RunPlan:
        table = _table("run", data, ("duration", "record_every", "particles_every"))
        with _context("run"):
            return cls(**table)


def _table(where: str, data: object, known: tuple[str, ...]) -> dict[str, Any]:
    """``data`` as a dict whose keys are all in ``known``, or an error naming the key."""
    if not isinstance(data, dict):
        raise TypeError(f"{where} must be a table, got {data!r}")
    for key in data:
        if key not in known:
            raise ValueError(
                f"{where}.{key} is not a known key (known: {', '.join(known)})"
                if where
                else f"{key} is not a known scene key (known: {', '.join(known)})"
            )
    return dict(data)


def _required(where: str, table: dict[str, Any], keys: tuple[str, ...]) -> None:
    for key in keys:
        if key not in table:
            raise ValueError(f"{where}.{key} is missing" if where else f"{key} is missing")


@contextmanager
def _context(where: str):
    """Prefix errors raised by the dataclasses with where they are in the file."""
    try:
        yield
    except (TypeError, ValueError) as error:
        raise type(error)(f"{where}: {error}") from None


# --- scene -> dict -----------------------------------------------------------------


def _material_dict(material: Material) -> dict[str, float]:
    return {key: getattr(material, key) for key in _MATERIAL_KEYS}


def _excitation_dict(excitation: Any) -> dict[str, Any]:
    data: dict[str, Any] = {"kind": excitation.kind}
    if isinstance(excitation, Accelerogram):
        data["time"] = excitation.time.tolist()
        data["acceleration"] = excitation.acceleration.tolist()
        return data
    for f in dataclasses.fields(excitation):
        value = getattr(excitation, f.name)
        data[f.name] = list(value) if isinstance(value, tuple) else value
    return data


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
        return data

    data: dict[str, Any] = {"dt": scene.dt, "gravity": list(scene.gravity)}
    if scene.time != 0.0:
        data["time"] = scene.time
    if scene.step != 0:
        data["step"] = scene.step
    if scene.contact_method != "chord":
        data["contact_method"] = scene.contact_method
    data["material"] = _material_dict(scene.material)
    particles = [grain(p) for p in scene.particles]
    walls = [wall(w) for w in scene.walls]
    if names:
        data["materials"] = {label: _material_dict(m) for m, label in names.items()}
    if not isinstance(scene.excitation, NoExcitation):
        data["excitation"] = _excitation_dict(scene.excitation)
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
    if scene.continuation is not None:
        data["continuation"] = {
            key: value.tolist() if isinstance(value, np.ndarray) else value
            for key, value in scene.continuation.items()
        }
    return data


# --- dict -> scene -----------------------------------------------------------------


def _material_from(where: str, data: object) -> Material:
    table = _table(where, data, _MATERIAL_KEYS)
    _required(where, table, _MATERIAL_KEYS)
    with _context(where):
        return Material(**table)


def scene_from_dict(data: object) -> Scene:
    """The `Scene` of `scene_to_dict` data; unknown keys are refused, naming the key."""
    top = _table("", data, _SCENE_KEYS)
    _required("", top, ("dt", "material", "particles"))
    default = _material_from("material", top["material"])
    named_tables = top.get("materials", {})
    if not isinstance(named_tables, dict):
        raise TypeError(f"materials must be a table of named materials, got {named_tables!r}")
    named = {
        label: _material_from(f"materials.{label}", table) for label, table in named_tables.items()
    }

    def material(where: str, table: dict[str, Any]) -> Material | None:
        if "material" not in table:
            return None
        label = table.pop("material")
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
        table = _table(where, raw, keys)
        _required(where, table, _SHAPE_KEYS[shape])
        del table["shape"]
        mat = material(where, table)
        with _context(where):
            particles.append((Ellipse if shape == "ellipse" else Disk)(**table, material=mat))
    walls = []
    for k, raw in enumerate(_list("walls", top.get("walls", []))):
        where = f"walls[{k}]"
        table = _table(where, raw, ("point", "normal", "material"))
        mat = material(where, table)
        with _context(where):
            walls.append(Wall(**table, material=mat))
    preloads = []
    for k, raw in enumerate(_list("preloads", top.get("preloads", []))):
        where = f"preloads[{k}]"
        table = _table(where, raw, ("i", "j", "spring", "wall"))
        _required(where, table, ("i", "j", "spring"))
        with _context(where):
            preloads.append(Preload(**table))
    extra = {
        key: top[key]
        for key in (
            "gravity",
            "time",
            "step",
            "contact_method",
            "reference_position",
            "reference_angle",
            "continuation",
        )
        if key in top
    }
    if "excitation" in top:
        extra["excitation"] = _excitation_from("excitation", top["excitation"])
    with _context("scene"):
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


def _excitation_from(where: str, data: object) -> Any:
    if not isinstance(data, dict):
        raise TypeError(f"{where} must be a table, got {data!r}")
    cls = _EXCITATIONS.get(data.get("kind"))
    if cls is None:
        return excitation_from_flat(data)  # refuses the kind, naming the known ones
    fields = dataclasses.fields(cls)
    _table(where, data, ("kind", *(f.name for f in fields)))
    _required(where, data, tuple(f.name for f in fields if f.default is dataclasses.MISSING))
    with _context(where):
        return excitation_from_flat(data)


# --- files -------------------------------------------------------------------------


def atomic_write(path: str | os.PathLike[str], write: Callable[[Path], None]) -> None:
    """Call ``write(temporary_path)``, flush it to disk and rename it to ``path``, so that
    a crash mid-write leaves the previous file intact."""
    path = Path(path)
    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        write(temporary)
        with open(temporary, "rb+") as handle:
            os.fsync(handle.fileno())
        os.replace(temporary, path)
    finally:
        temporary.unlink(missing_ok=True)


def _format(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix not in (".toml", ".json"):
        raise ValueError(f"scene file must end in .toml or .json, got {str(path)!r}")
    return suffix[1:]


def save_scene(scene: Scene, path: str | os.PathLike[str], run: RunPlan | None = None) -> None:
    """Write ``scene`` (and optionally a ``[run]`` table) to a .toml or .json file."""
    path = Path(path)
    kind = _format(path)
    data = scene_to_dict(scene)
    if run is not None:
        data["run"] = {k: v for k, v in dataclasses.asdict(run).items() if v is not None}
    text = tomli_w.dumps(data) if kind == "toml" else json.dumps(data, indent=1)
    atomic_write(path, lambda temporary: temporary.write_text(text, encoding="utf-8"))


def read_file(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The raw data of a scene file; a file that does not parse is refused."""
    path = Path(path)
    kind = _format(path)
    try:
        text = path.read_text(encoding="utf-8")
        data = tomllib.loads(text) if kind == "toml" else json.loads(text)
    except (tomllib.TOMLDecodeError, json.JSONDecodeError, UnicodeDecodeError) as error:
        raise ValueError(f"{path}: not a valid {kind.upper()} scene file ({error})") from None
    if not isinstance(data, dict):  # a damaged file, not a wrong argument
        raise ValueError(f"{path}: a scene file holds a table, got {type(data).__name__}")  # noqa: TRY004
    return data


def load_scene(path: str | os.PathLike[str]) -> Scene:
    """The scene of a file; its ``[run]`` table, if any, is checked and left out."""
    data = read_file(path)
    with _context(str(path)):
        if "run" in data:
            RunPlan.from_dict(data.pop("run"))
        return scene_from_dict(data)


def load_run_plan(path: str | os.PathLike[str]) -> RunPlan | None:
    """The ``[run]`` table of a scene file, or None."""
    data = read_file(path)
    with _context(str(path)):
        return RunPlan.from_dict(data["run"]) if "run" in data else None
