"""Scenario dataclasses: materials, shapes, excitations and the `Scene` that holds them.

Every check happens in ``__post_init__`` and raises ``ValueError`` or ``TypeError``
naming the field and the value, worded as the Rust kernel words it. SI units, per unit
thickness (DESIGN.md section 1). The scene check of DESIGN.md section 5 lives in
`deem.checks`, the file formats in `deem.files`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from numbers import Integral, Real
from os import PathLike
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from deem import theory

if TYPE_CHECKING:
    from deem.checks import Finding


def _real(owner: str, name: str, value: object) -> float:
    """``value`` as a finite float, or a ``TypeError``/``ValueError`` naming ``owner.name``."""
    value = _number(owner, name, value)
    if not math.isfinite(value):
        raise ValueError(f"{owner}.{name} must be finite, got {value}")
    return value


MAX_LENGTH = 1e30
"""Largest length [m] deem accepts (coordinates, semi-axes, radii); sizes must also be at
least ``1 / MAX_LENGTH``. The contact geometry works with up to fourth powers of lengths:
measured, it misclassifies pairs from sizes of 1e78 m (overflow) and 1e-170 m
(underflow) on; 1e30 leaves a wide margin and is far beyond any grain (docs/robustness.md).
The kernel applies the same rule."""


def _length(owner: str, name: str, value: object) -> float:
    """``value`` as a finite float within +-`MAX_LENGTH`, or an error naming ``owner.name``."""
    value = _real(owner, name, value)
    if abs(value) > MAX_LENGTH:
        raise ValueError(f"{owner}.{name} must be within +-{MAX_LENGTH:g} m, got {value}")
    return value


def _size(owner: str, name: str, value: object) -> float:
    """``value`` as a finite float in [1 / `MAX_LENGTH`, `MAX_LENGTH`], or an error naming
    ``owner.name``."""
    value = _positive(owner, name, value)
    if not 1.0 / MAX_LENGTH <= value <= MAX_LENGTH:
        raise ValueError(
            f"{owner}.{name} must be in [{1.0 / MAX_LENGTH:g}, {MAX_LENGTH:g}] m, got {value}"
        )
    return value


def _positive(owner: str, name: str, value: object) -> float:
    """``value`` as a finite float > 0, or an error naming ``owner.name``."""
    value = _number(owner, name, value)
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"{owner}.{name} must be finite and > 0, got {value}")
    return value


def _non_negative(owner: str, name: str, value: object) -> float:
    """``value`` as a finite float >= 0, or an error naming ``owner.name``."""
    value = _number(owner, name, value)
    if not (math.isfinite(value) and value >= 0.0):
        raise ValueError(f"{owner}.{name} must be finite and >= 0, got {value}")
    return value


def _number(owner: str, name: str, value: object) -> float:
    """``value`` as a float (any, NaN included), or a ``TypeError`` naming ``owner.name``."""
    if isinstance(value, bool) or not isinstance(value, Real):
        raise TypeError(f"{owner}.{name} must be a real number, got {value!r}")
    return float(value)


def _index(owner: str, name: str, value: object) -> int:
    """``value`` as an int >= 0, or an error naming ``owner.name``."""
    if isinstance(value, bool) or not isinstance(value, Integral):
        raise TypeError(f"{owner}.{name} must be an integer, got {value!r}")
    if value < 0:
        raise ValueError(f"{owner}.{name} must be >= 0, got {value}")
    return int(value)


def _flag(owner: str, name: str, value: object) -> bool:
    if not isinstance(value, bool | np.bool_):
        raise TypeError(f"{owner}.{name} must be a bool, got {value!r}")
    return bool(value)


def _pair(owner: str, name: str, value: object) -> tuple[float, float]:
    """``value`` as a pair of finite floats, or an error naming ``owner.name``."""
    try:
        x, y = value  # type: ignore[misc]
    except (TypeError, ValueError):
        raise TypeError(f"{owner}.{name} must be a pair of numbers, got {value!r}") from None
    return (_real(owner, f"{name}[0]", x), _real(owner, f"{name}[1]", y))


def _unit(owner: str, name: str, value: object) -> tuple[float, float]:
    """``value`` as a nonzero pair, normalised to unit length."""
    x, y = _pair(owner, name, value)
    length = math.hypot(x, y)
    if not (length > 0.0 and math.isfinite(length)):
        raise ValueError(f"{owner}.{name} must be a nonzero finite vector, got ({x}, {y})")
    return (x / length, y / length)


def _array(owner: str, name: str, value: object, shape: tuple[int | None, ...]) -> np.ndarray:
    """``value`` as a read-only finite float64 array of ``shape`` (None: any length)."""
    try:
        array = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError(f"{owner}.{name} must be an array of numbers, got {value!r}") from None
    if array.ndim != len(shape) or any(
        s is not None and s != t for s, t in zip(shape, array.shape)
    ):
        wanted = "[" + ", ".join("k" if s is None else str(s) for s in shape) + "]"
        raise ValueError(f"{owner}.{name} must have shape {wanted}, got {list(array.shape)}")
    bad = np.flatnonzero(~np.isfinite(array.reshape(-1)))
    if bad.size:
        where = np.unravel_index(bad[0], array.shape)
        index = "".join(f"[{int(k)}]" for k in where)
        raise ValueError(f"{owner}.{name}{index} must be finite, got {array[where]}")
    array.flags.writeable = False
    return array


# --- materials ---------------------------------------------------------------------


@dataclass(frozen=True)
class Material:
    """What a grain or a wall is made of: the linear spring-dashpot of DESIGN.md section 3.

    When two sides of a contact differ, the kernel uses the arithmetic mean of their
    stiffnesses and dampings and the smaller friction (`Material.mix`); a grain's mass
    comes from its own density (`mass_and_inertia`).

    Args:
        density: areal density [kg/m^2] (mass per unit area of the 2D section, that is
            per unit thickness): a grain's mass is ``density * area``.
        normal_stiffness: normal spring ``k_n`` [N/m], > 0.
        tangential_stiffness: tangential spring ``k_t`` [N/m], >= 0.
        normal_damping: normal dashpot ``c_n`` [kg/s], >= 0.
        tangential_damping: tangential dashpot ``c_t`` [kg/s], >= 0.
        friction: Coulomb coefficient ``mu`` [-], >= 0.

    >>> Material.konagai1996().normal_stiffness
    30000.0
    """

    density: float
    normal_stiffness: float
    tangential_stiffness: float
    normal_damping: float
    tangential_damping: float
    friction: float

    def __post_init__(self) -> None:
        for name in ("density", "normal_stiffness"):
            object.__setattr__(self, name, _positive("material", name, getattr(self, name)))
        for name in ("tangential_stiffness", "normal_damping", "tangential_damping", "friction"):
            object.__setattr__(self, name, _non_negative("material", name, getattr(self, name)))

    @classmethod
    def konagai1996(cls) -> Material:
        """Table 1 of Konagai et al. (the paper), as printed.

        density 2.0e4 kg/m^2, k_n 3.0e4 N/m, k_t 1.0e4 N/m, c_n = c_t = 5.0 kg/s, mu 1.0
        (the paper's time step is 1.0e-4 s).

        The printed density is doubtful (DESIGN.md section 3): `deem.builders.preset_material`
        explains why and gives the presets' 37.5 kg/m^2. ``scene.check()`` reports its
        effects; choose the density of your model explicitly, e.g.
        ``dataclasses.replace(Material.konagai1996(), density=...)``.

        >>> Material.konagai1996().density
        20000.0
        """
        return cls(
            density=2.0e4,
            normal_stiffness=3.0e4,
            tangential_stiffness=1.0e4,
            normal_damping=5.0,
            tangential_damping=5.0,
            friction=1.0,
        )

    @classmethod
    def with_restitution(
        cls,
        restitution: float,
        reference_mass: float,
        *,
        density: float,
        normal_stiffness: float,
        tangential_stiffness: float,
        tangential_damping: float,
        friction: float,
    ) -> Material:
        """A material whose normal damping gives ``restitution`` for ``reference_mass``.

        The dashpot ``c_n`` is a constant [kg/s], so the restitution is exact only for a
        contact whose effective mass ``m_i m_j / (m_i + m_j)`` (the grain's own mass
        against a wall or a bonded grain) equals ``reference_mass``. The damping ratio
        ``c_n / (2 sqrt(k_n m))`` falls as the mass grows: heavier pairs bounce more
        (restitution towards 1), lighter pairs less. Two equal free grains of mass ``m``
        have effective mass ``m/2``. `Material.restitution` gives the value for any mass.

        Args:
            restitution: wanted coefficient of restitution, in (0, 1].
            reference_mass: effective mass [kg] at which it holds.
            density, normal_stiffness, tangential_stiffness, tangential_damping,
                friction: as for `Material`.

        >>> m = Material.with_restitution(0.5, 1.0, density=2.5e3, normal_stiffness=1e5,
        ...     tangential_stiffness=3e4, tangential_damping=0.0, friction=0.5)
        >>> round(m.restitution(1.0), 12), m.restitution(4.0) > 0.5
        (0.5, True)
        """
        damping = theory.damping_from_restitution(
            _number("material", "restitution", restitution),
            _positive("material", "normal_stiffness", normal_stiffness),
            _positive("material", "reference_mass", reference_mass),
        )
        return cls(
            density=density,
            normal_stiffness=normal_stiffness,
            tangential_stiffness=tangential_stiffness,
            normal_damping=damping,
            tangential_damping=tangential_damping,
            friction=friction,
        )

    def restitution(self, mass: float) -> float:
        """Coefficient of restitution of a contact of effective mass ``mass`` [kg]
        (the exact no-tension value, `deem.theory.restitution_from_damping`)."""
        return theory.restitution_from_damping(self.normal_damping, self.normal_stiffness, mass)

    def row(self) -> tuple[float, ...]:
        """The six values in the column order of the kernel's ``materials`` array."""
        return tuple(getattr(self, f.name) for f in dataclasses.fields(self))

    def mix(self, other: Material | None) -> Material:
        """The material of a contact of this side with ``other`` (None: the same), by
        `mix_rows`; its density is this side's.

        >>> Material.konagai1996().mix(dataclasses.replace(Material.konagai1996(),
        ...     normal_stiffness=1.0e4, friction=0.5)).normal_stiffness
        20000.0
        """
        return self if other is None else Material(*mix_rows(self.row(), other.row()))


def mix_rows(first: Any, second: Any) -> np.ndarray:
    """Contact parameters of two sides, as the kernel mixes them (docs/core-interface.md):
    the arithmetic mean of the stiffnesses and the dampings, the smaller friction.

    ``first`` and ``second`` are material rows [..., 6] in `Material.row` order
    (broadcast against each other); the result has the same columns, with the density
    of ``first`` (a grain's mass comes from its own density).
    """
    first, second = np.asarray(first, dtype=np.float64), np.asarray(second, dtype=np.float64)
    mixed = 0.5 * (first + second)
    mixed[..., 0] = first[..., 0]
    mixed[..., 5] = np.minimum(first[..., 5], second[..., 5])
    return mixed


def mass_and_inertia(density: Any, a: Any, b: Any) -> tuple[Any, Any]:
    """Mass ``m = density pi a b`` [kg] and moment of inertia ``m (a^2 + b^2) / 4``
    [kg m^2] about the center of an ``a`` x ``b`` ellipse (a disk of radius r: a = b = r,
    ``m r^2 / 2``), per unit thickness; floats or numpy arrays, broadcast.

    >>> mass_and_inertia(2.0, 1.0, 1.0)[1] == math.pi
    True
    """
    mass = density * math.pi * a * b
    return mass, mass * (a**2 + b**2) / 4.0


# --- shapes ------------------------------------------------------------------------


def _check_grain(grain: Ellipse | Disk, owner: str) -> None:
    for name in ("x", "y"):
        object.__setattr__(grain, name, _length(owner, name, getattr(grain, name)))
    for name in ("angle", "vx", "vy", "omega"):
        object.__setattr__(grain, name, _real(owner, name, getattr(grain, name)))
    object.__setattr__(grain, "bonded", _flag(owner, "bonded", grain.bonded))
    if grain.material is not None and not isinstance(grain.material, Material):
        raise TypeError(f"{owner}.material must be a Material or None, got {grain.material!r}")


@dataclass(frozen=True)
class Ellipse:
    """An elliptical grain.

    Args:
        x, y: center [m].
        a: semi-axis along the body x-axis [m].
        b: semi-axis along the body y-axis [m].
        angle: orientation of the body x-axis [rad, counter-clockwise].
        vx, vy: initial velocity [m/s].
        omega: initial angular velocity [rad/s].
        bonded: fixed to the base (never integrated).
        material: its own material; None takes the scene's.

    >>> Ellipse(0.0, 0.0, a=0.015, b=0.010).a
    0.015
    """

    x: float
    y: float
    a: float
    b: float
    angle: float = 0.0
    vx: float = 0.0
    vy: float = 0.0
    omega: float = 0.0
    bonded: bool = False
    material: Material | None = None

    def __post_init__(self) -> None:
        _check_grain(self, "ellipse")
        for name in ("a", "b"):
            object.__setattr__(self, name, _size("ellipse", name, getattr(self, name)))

    @property
    def area(self) -> float:
        """Area [m^2]."""
        return math.pi * self.a * self.b


@dataclass(frozen=True)
class Disk:
    """A circular grain of radius ``r`` [m] centered at ``(x, y)``; other fields as
    for `Ellipse`.

    >>> Disk(0.0, 0.0, r=0.01).r
    0.01
    """

    x: float
    y: float
    r: float
    angle: float = 0.0
    vx: float = 0.0
    vy: float = 0.0
    omega: float = 0.0
    bonded: bool = False
    material: Material | None = None

    def __post_init__(self) -> None:
        _check_grain(self, "disk")
        object.__setattr__(self, "r", _size("disk", "r", self.r))

    @property
    def area(self) -> float:
        """Area [m^2]."""
        return math.pi * self.r * self.r


@dataclass(frozen=True)
class Wall:
    """An infinite straight wall: the line through ``point`` with ``normal`` pointing
    into the free side, where the grains are. The normal is normalised here.

    >>> Wall(point=(0.0, 0.0), normal=(0.0, 2.0)).normal
    (0.0, 1.0)
    """

    point: tuple[float, float] = (0.0, 0.0)
    normal: tuple[float, float] = (0.0, 1.0)
    material: Material | None = None

    def __post_init__(self) -> None:
        point = _pair("wall", "point", self.point)
        object.__setattr__(
            self, "point", tuple(_length("wall", f"point[{k}]", v) for k, v in enumerate(point))
        )
        object.__setattr__(self, "normal", _unit("wall", "normal", self.normal))
        if self.material is not None and not isinstance(self.material, Material):
            raise TypeError(f"wall.material must be a Material or None, got {self.material!r}")


Particle = Ellipse | Disk
Shape = Ellipse | Disk | Wall


# --- excitations -------------------------------------------------------------------
#
# Each excitation is the base acceleration ub''(t) of docs/core-interface.md; its
# ``acceleration`` evaluates the kernel's formula in numpy with the same operation
# order, so the two agree to the last bit or two of the sine.


def _times(t: object) -> np.ndarray:
    return np.asarray(t, dtype=np.float64)


def _along(direction: tuple[float, float], scalar: np.ndarray) -> np.ndarray:
    return scalar[..., None] * np.asarray(direction)


@dataclass(frozen=True)
class NoExcitation:
    """No shaking: the base stays at rest."""

    kind: ClassVar[str] = "none"
    frequency: ClassVar[None] = None

    def base_acceleration(self, t: object) -> np.ndarray:
        """Base acceleration [m/s^2] at times ``t`` [s]: shape ``t.shape + (2,)``."""
        return np.zeros(_times(t).shape + (2,))

    def current_amplitude(self, t: object) -> np.ndarray:
        """Current amplitude [m/s^2] at times ``t`` (as recorded in ``amplitude``)."""
        return np.zeros(_times(t).shape)

    def to_flat(self) -> dict[str, Any]:
        return {"kind": self.kind}


@dataclass(frozen=True)
class GrowingSine:
    """The paper's sine with linearly growing amplitude, ``rate t sin(2 pi f t)``.

    Args:
        rate: growth of the amplitude [m/s^3] (the paper: 0.04 in the experiments,
            1.97 = 197 gal/s in the simulations).
        frequency: [Hz].
        direction: of the acceleration, normalised here (default horizontal).

    >>> float(GrowingSine(rate=1.97, frequency=4.0).current_amplitude(2.0))
    3.94
    """

    rate: float
    frequency: float
    direction: tuple[float, float] = (1.0, 0.0)
    kind: ClassVar[str] = "growing_sine"

    def __post_init__(self) -> None:
        object.__setattr__(self, "rate", _positive("excitation", "rate", self.rate))
        object.__setattr__(self, "frequency", _positive("excitation", "frequency", self.frequency))
        object.__setattr__(self, "direction", _unit("excitation", "direction", self.direction))

    def base_acceleration(self, t: object) -> np.ndarray:
        """Base acceleration [m/s^2] at times ``t`` [s]: shape ``t.shape + (2,)``."""
        t = _times(t)
        return _along(self.direction, self.rate * t * np.sin(2.0 * np.pi * self.frequency * t))

    def current_amplitude(self, t: object) -> np.ndarray:
        """Current amplitude ``rate t`` [m/s^2]."""
        return self.rate * _times(t)

    def to_flat(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "rate": self.rate,
            "frequency": self.frequency,
            "direction": np.array(self.direction),
        }


@dataclass(frozen=True)
class Sine:
    """A constant-amplitude sine ``amplitude sin(2 pi f t)``.

    Args:
        amplitude: [m/s^2], > 0.
        frequency: [Hz].
        direction: of the acceleration, normalised here (default horizontal).
    """

    amplitude: float
    frequency: float
    direction: tuple[float, float] = (1.0, 0.0)
    kind: ClassVar[str] = "sine"

    def __post_init__(self) -> None:
        object.__setattr__(self, "amplitude", _positive("excitation", "amplitude", self.amplitude))
        object.__setattr__(self, "frequency", _positive("excitation", "frequency", self.frequency))
        object.__setattr__(self, "direction", _unit("excitation", "direction", self.direction))

    def base_acceleration(self, t: object) -> np.ndarray:
        """Base acceleration [m/s^2] at times ``t`` [s]: shape ``t.shape + (2,)``."""
        t = _times(t)
        return _along(self.direction, self.amplitude * np.sin(2.0 * np.pi * self.frequency * t))

    def current_amplitude(self, t: object) -> np.ndarray:
        """The amplitude at times ``t``: constant."""
        return np.full(_times(t).shape, self.amplitude)

    def to_flat(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "amplitude": self.amplitude,
            "frequency": self.frequency,
            "direction": np.array(self.direction),
        }


@dataclass(frozen=True)
class HalfSinePulse:
    """One half-sine pulse ``amplitude sin(pi (t - start) / duration)`` for
    ``start <= t <= start + duration``, zero otherwise.

    Args:
        amplitude: peak acceleration [m/s^2], > 0.
        duration: pulse length [s], > 0.
        start: pulse start [s], >= 0.
        direction: of the acceleration, normalised here (default horizontal).
    """

    amplitude: float
    duration: float
    start: float = 0.0
    direction: tuple[float, float] = (1.0, 0.0)
    kind: ClassVar[str] = "half_sine"

    def __post_init__(self) -> None:
        object.__setattr__(self, "amplitude", _positive("excitation", "amplitude", self.amplitude))
        object.__setattr__(self, "duration", _positive("excitation", "duration", self.duration))
        object.__setattr__(self, "start", _non_negative("excitation", "start", self.start))
        object.__setattr__(self, "direction", _unit("excitation", "direction", self.direction))

    @property
    def frequency(self) -> float:
        """Frequency [Hz] of the sine whose half the pulse is, ``1 / (2 duration)``."""
        return 0.5 / self.duration

    def _active(self, t: np.ndarray) -> np.ndarray:
        return (t >= self.start) & (t <= self.start + self.duration)

    def base_acceleration(self, t: object) -> np.ndarray:
        """Base acceleration [m/s^2] at times ``t`` [s]: shape ``t.shape + (2,)``."""
        t = _times(t)
        pulse = self.amplitude * np.sin(np.pi * (t - self.start) / self.duration)
        return _along(self.direction, np.where(self._active(t), pulse, 0.0))

    def current_amplitude(self, t: object) -> np.ndarray:
        """``amplitude`` while the pulse lasts, 0 outside."""
        return np.where(self._active(_times(t)), self.amplitude, 0.0)

    def to_flat(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "amplitude": self.amplitude,
            "duration": self.duration,
            "start": self.start,
            "direction": np.array(self.direction),
        }


@dataclass(frozen=True, eq=False)
class Accelerogram:
    """A recorded base acceleration, interpolated linearly, zero outside the record.

    Args:
        time: sample times [s], shape [k], finite and strictly increasing.
        acceleration: [m/s^2], shape [k] (horizontal) or [k, 2] (x and y).

    >>> rec = Accelerogram(time=[0.0, 1.0], acceleration=[0.0, 2.0])
    >>> rec.base_acceleration(0.25)
    array([0.5, 0. ])
    """

    time: np.ndarray
    acceleration: np.ndarray
    kind: ClassVar[str] = "record"
    frequency: ClassVar[None] = None

    def __post_init__(self) -> None:
        time = _array("excitation", "time", self.time, (None,))
        if time.size == 0:
            raise ValueError("excitation.time must hold at least one sample, got 0")
        steps = np.diff(time)
        if np.any(steps <= 0.0):
            k = int(np.flatnonzero(steps <= 0.0)[0]) + 1
            raise ValueError(
                f"excitation.time must be strictly increasing, got time[{k}] = {time[k]} "
                f"after {time[k - 1]}"
            )
        try:
            one_column = np.ndim(self.acceleration) == 1
        except ValueError:  # ragged rows: let _array say so
            one_column = False
        shape = (time.size,) if one_column else (time.size, 2)
        acceleration = _array("excitation", "acceleration", self.acceleration, shape)
        if acceleration.ndim == 1:
            acceleration = np.stack([acceleration, np.zeros_like(acceleration)], axis=1)
            acceleration.flags.writeable = False
        object.__setattr__(self, "time", time)
        object.__setattr__(self, "acceleration", acceleration)

    @classmethod
    def from_csv(cls, path: str | PathLike[str], *, scale: float = 1.0) -> Accelerogram:
        """Read a CSV of time [s] and acceleration: two columns (horizontal) or three
        (x, y). A first line that is not numbers is taken as a header. ``scale``
        multiplies the accelerations (e.g. 0.01 for gal, 9.80665 for g)."""
        scale = _positive("excitation", "scale", scale)
        with open(path, encoding="utf-8") as handle:
            lines = [line for line in handle if line.strip()]
        try:
            float(lines[0].split(",")[0])
        except (ValueError, IndexError):
            lines = lines[1:]
        try:
            table = np.loadtxt(lines, delimiter=",", ndmin=2, dtype=np.float64)
        except ValueError as error:
            raise ValueError(f"{path}: not a CSV of numbers ({error})") from None
        if table.shape[1] not in (2, 3):
            raise ValueError(
                f"{path}: an accelerogram CSV has 2 or 3 columns, got {table.shape[1]}"
            )
        acceleration = table[:, 1] if table.shape[1] == 2 else table[:, 1:]
        return cls(time=table[:, 0], acceleration=scale * acceleration)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Accelerogram):
            return NotImplemented
        return np.array_equal(self.time, other.time) and np.array_equal(
            self.acceleration, other.acceleration
        )

    __hash__ = None  # type: ignore[assignment]

    def base_acceleration(self, t: object) -> np.ndarray:
        """Base acceleration [m/s^2] at times ``t`` [s]: shape ``t.shape + (2,)``."""
        t = _times(t)
        time, acc = self.time, self.acceleration
        # The kernel's formula: k the first sample after t, a_{k-1} (1 - w) + a_k w.
        k = np.clip(np.searchsorted(time, t, side="right"), 1, max(time.size - 1, 1))
        if time.size == 1:
            out = np.broadcast_to(acc[0], t.shape + (2,)).copy()
        else:
            w = ((t - time[k - 1]) / (time[k] - time[k - 1]))[..., None]
            out = acc[k - 1] * (1.0 - w) + acc[k] * w
            out[t == time[-1]] = acc[-1]
        out[(t < time[0]) | (t > time[-1])] = 0.0
        return out

    def current_amplitude(self, t: object) -> np.ndarray:
        """``|ub''(t)|`` [m/s^2]."""
        return np.hypot(*np.moveaxis(self.base_acceleration(t), -1, 0))

    def to_flat(self) -> dict[str, Any]:
        return {"kind": self.kind, "time": self.time, "acceleration": self.acceleration}


Excitation = NoExcitation | GrowingSine | Sine | HalfSinePulse | Accelerogram


_EXCITATIONS: dict[str, type] = {
    kind.kind: kind for kind in (NoExcitation, GrowingSine, Sine, HalfSinePulse, Accelerogram)
}


def excitation_from_flat(flat: dict[str, Any]) -> Excitation:
    """The excitation dataclass of a kernel excitation dict (docs/core-interface.md)."""
    kind = flat.get("kind")
    if kind not in _EXCITATIONS:
        known = ", ".join(repr(k) for k in _EXCITATIONS)
        raise ValueError(f"excitation.kind must be one of {known}, got {kind!r}")
    values = {k: v for k, v in flat.items() if k != "kind"}
    if isinstance(values.get("direction"), np.ndarray):
        values["direction"] = tuple(values["direction"].tolist())
    return _EXCITATIONS[kind](**values)


# --- scenes ------------------------------------------------------------------------


@dataclass(frozen=True)
class Preload:
    """A contact that starts loaded: its tangential spring already carries ``spring``.

    This is how a grain placed at its rest state, or a pile carried over from a
    settling run, keeps the friction forces that hold it (DESIGN.md section 3).

    Args:
        i: the first particle (index into ``scene.particles``).
        j: the second particle (``j > i``), or with ``wall=True`` the index of a wall.
        spring: the tangential spring force [N] the contact exerts on particle ``i``,
            world frame (the kernel's ``history_spring``, docs/core-interface.md).
        wall: whether ``j`` names a wall.
    """

    i: int
    j: int
    spring: tuple[float, float]
    wall: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "i", _index("preload", "i", self.i))
        object.__setattr__(self, "j", _index("preload", "j", self.j))
        object.__setattr__(self, "spring", _pair("preload", "spring", self.spring))
        object.__setattr__(self, "wall", _flag("preload", "wall", self.wall))
        if not self.wall and self.j <= self.i:
            raise ValueError(f"preload.j must be > preload.i = {self.i}, got {self.j}")


def _tuple_of(owner: str, value: object, kinds: type | tuple[type, ...], what: str) -> tuple:
    if isinstance(value, str | bytes) or not isinstance(value, Iterable):
        raise TypeError(f"scene.{owner} must be a sequence of {what}, got {value!r}")
    items = tuple(value)
    for k, item in enumerate(items):
        if not isinstance(item, kinds):
            raise TypeError(f"scene.{owner}[{k}] must be {what}, got {item!r}")
    return items


#: The ways a pair of two ellipses (or an ellipse and a disk) can be solved
#: (docs/geometry.md): the paper's chord method (the default) and the Perram–Wertheim
#: contact function. Disk–disk and wall pairs always use their closed forms.
CONTACT_METHODS = ("chord", "perram-wertheim")


def _contact_method(owner: str, value: object) -> str:
    """``value`` if it names a contact method, else an error naming ``owner``."""
    if not isinstance(value, str) or value not in CONTACT_METHODS:
        error = ValueError if isinstance(value, str) else TypeError
        raise error(f"{owner} must be 'chord' or 'perram-wertheim', got {value!r}")
    return value


#: The keys of the kernel's exact continuation state (docs/core-interface.md), with the
#: dtype and the columns of each (0: one dimension, None: a scalar).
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


def _continuation(value: object) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise TypeError(f"scene.continuation must be a dict, got {value!r}")
    if set(value) != set(CONTINUATION_KEYS):
        raise ValueError(
            f"scene.continuation must have the keys {', '.join(CONTINUATION_KEYS)}, "
            f"got {', '.join(map(str, value))}"
        )
    out: dict[str, Any] = {}
    for key, (kind, cols) in CONTINUATION_KEYS.items():
        if cols is None:
            out[key] = (_real if kind is float else _index)("scene.continuation", key, value[key])
        else:
            arr = np.array(value[key], dtype=kind)
            out[key] = arr.reshape(-1, cols) if cols else arr.reshape(-1)
    return out


@dataclass(frozen=True, kw_only=True, eq=False)
class Scene:
    """Everything a run starts from: grains, walls, materials, gravity, shaking, step.

    Args:
        particles: the grains (`Ellipse`, `Disk`), at least one.
        material: the material of every grain and wall that names none of its own.
        dt: time step [s].
        walls: straight walls (`Wall`).
        gravity: [m/s^2], default (0, -9.81).
        excitation: the base acceleration (default `NoExcitation`).
        preloads: contacts that start with a loaded tangential spring (`Preload`),
            kept sorted in the kernel's order (by ``i``, then ``j``, walls last).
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

    def __post_init__(self) -> None:
        if not isinstance(self.material, Material):
            raise TypeError(f"scene.material must be a Material, got {self.material!r}")
        particles = _tuple_of("particles", self.particles, (Ellipse, Disk), "an Ellipse or a Disk")
        if not particles:
            raise ValueError("scene.particles must not be empty, got 0 particles")
        # A grain that names the scene's own material is the same as one naming none.
        particles = tuple(
            dataclasses.replace(p, material=None) if p.material == self.material else p
            for p in particles
        )
        walls = tuple(
            dataclasses.replace(w, material=None) if w.material == self.material else w
            for w in _tuple_of("walls", self.walls, Wall, "a Wall")
        )
        object.__setattr__(self, "particles", particles)
        object.__setattr__(self, "walls", walls)
        object.__setattr__(self, "dt", _positive("scene", "dt", self.dt))
        object.__setattr__(self, "gravity", _pair("scene", "gravity", self.gravity))
        if not isinstance(self.excitation, tuple(_EXCITATIONS.values())):
            raise TypeError(f"scene.excitation must be an excitation, got {self.excitation!r}")
        object.__setattr__(self, "time", _real("scene", "time", self.time))
        object.__setattr__(self, "step", _index("scene", "step", self.step))
        n = len(particles)
        for name, shape in (("reference_position", (n, 2)), ("reference_angle", (n,))):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, _array("scene", name, getattr(self, name), shape))
        preloads = _tuple_of("preloads", self.preloads, Preload, "a Preload")
        seen: set[tuple[int, int, bool]] = set()
        for k, p in enumerate(preloads):
            limit, what = (len(walls), "walls") if p.wall else (n, "particles")
            if p.i >= n:
                raise ValueError(f"scene.preloads[{k}].i must be < {n} particles, got {p.i}")
            if p.j >= limit:
                raise ValueError(f"scene.preloads[{k}].j must be < {limit} {what}, got {p.j}")
            if (p.i, p.j, p.wall) in seen:
                raise ValueError(f"scene.preloads[{k}] repeats the contact ({p.i}, {p.j})")
            if particles[p.i].bonded and (p.wall or particles[p.j].bonded):
                other = f"wall {p.j}" if p.wall else f"bonded particle {p.j}"
                raise ValueError(
                    f"scene.preloads[{k}] joins bonded particle {p.i} to {other}, "
                    "a pair the kernel never tests"
                )
            seen.add((p.i, p.j, p.wall))
        # The kernel's order: by i, then by j with walls after the particles.
        preloads = tuple(sorted(preloads, key=lambda p: (p.i, n + p.j if p.wall else p.j)))
        object.__setattr__(self, "preloads", preloads)
        if self.continuation is not None:
            object.__setattr__(self, "continuation", _continuation(self.continuation))
        _contact_method("scene.contact_method", self.contact_method)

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

        ps, n, w = self.particles, len(self.particles), len(self.walls)
        semi_axes = [(p.a, p.b) if isinstance(p, Ellipse) else (p.r, p.r) for p in ps]
        flat: dict[str, Any] = {
            "shape": np.array([isinstance(p, Ellipse) for p in ps], dtype=np.uint8),
            "position": np.array([(p.x, p.y) for p in ps], dtype=np.float64),
            "semi_axes": np.array(semi_axes, dtype=np.float64),
            "angle": np.array([p.angle for p in ps], dtype=np.float64),
            "velocity": np.array([(p.vx, p.vy) for p in ps], dtype=np.float64),
            "omega": np.array([p.omega for p in ps], dtype=np.float64),
            "bonded": np.array([p.bonded for p in ps], dtype=np.bool_),
            "material": np.array([row(p.material) for p in ps], dtype=np.uint32),
            "wall_point": np.array([wl.point for wl in self.walls], dtype=np.float64).reshape(w, 2),
            "wall_normal": np.array([wl.normal for wl in self.walls], dtype=np.float64).reshape(
                w, 2
            ),
            "wall_material": np.array([row(wl.material) for wl in self.walls], dtype=np.uint32),
        }
        flat["materials"] = np.array([m.row() for m in materials], dtype=np.float64)
        flat["gravity"] = np.array(self.gravity, dtype=np.float64)
        flat["dt"] = self.dt
        flat["excitation"] = self.excitation.to_flat()
        k = len(self.preloads)
        flat["history_i"] = np.array([p.i for p in self.preloads], dtype=np.uint32)
        flat["history_j"] = np.array(
            [n + p.j if p.wall else p.j for p in self.preloads], dtype=np.uint32
        )
        flat["history_spring"] = np.array(
            [p.spring for p in self.preloads], dtype=np.float64
        ).reshape(k, 2)
        flat["time"] = self.time
        flat["step"] = self.step
        flat["contact_method"] = self.contact_method
        if self.reference_position is not None:
            flat["reference_position"] = np.array(self.reference_position)
        if self.reference_angle is not None:
            flat["reference_angle"] = np.array(self.reference_angle)
        if self.continuation is not None:
            flat.update(self.continuation)
        return flat

    @classmethod
    def from_flat(cls, flat: dict[str, Any]) -> Scene:
        """The scene of a flat dict (the inverse of `to_flat`; `sim.state()` uses it)."""
        materials = [Material(*map(float, r)) for r in np.asarray(flat["materials"]).reshape(-1, 6)]

        def material(index: int) -> Material | None:
            return None if index == 0 else materials[index]

        particles: list[Particle] = []
        columns = zip(
            np.asarray(flat["shape"]).tolist(),
            np.asarray(flat["position"]).tolist(),
            np.asarray(flat["semi_axes"]).tolist(),
            np.asarray(flat["angle"]).tolist(),
            np.asarray(flat["velocity"]).tolist(),
            np.asarray(flat["omega"]).tolist(),
            np.asarray(flat["bonded"]).tolist(),
            np.asarray(flat["material"]).tolist(),
        )
        for shape, (x, y), (a, b), angle, (vx, vy), omega, bonded, mat in columns:
            motion = {"angle": angle, "vx": vx, "vy": vy, "omega": omega, "bonded": bool(bonded)}
            if shape == 1:
                particles.append(Ellipse(x, y, a, b, **motion, material=material(mat)))
            else:
                particles.append(Disk(x, y, a, **motion, material=material(mat)))
        walls = [
            Wall(point=tuple(p), normal=tuple(nrm), material=material(m))
            for p, nrm, m in zip(
                np.asarray(flat["wall_point"]).reshape(-1, 2).tolist(),
                np.asarray(flat["wall_normal"]).reshape(-1, 2).tolist(),
                np.asarray(flat["wall_material"]).tolist(),
            )
        ]
        n = len(particles)
        preloads = [
            Preload(i, j - n, tuple(s), wall=True) if j >= n else Preload(i, j, tuple(s))
            for i, j, s in zip(
                np.asarray(flat["history_i"]).tolist(),
                np.asarray(flat["history_j"]).tolist(),
                np.asarray(flat["history_spring"]).reshape(-1, 2).tolist(),
            )
        ]
        return cls(
            particles=particles,
            material=materials[0],
            dt=float(flat["dt"]),
            walls=walls,
            gravity=tuple(np.asarray(flat["gravity"], dtype=np.float64).tolist()),
            excitation=excitation_from_flat(flat["excitation"]),
            preloads=preloads,
            time=float(flat.get("time", 0.0)),
            step=int(flat.get("step", 0)),
            reference_position=flat.get("reference_position"),
            reference_angle=flat.get("reference_angle"),
            continuation=(
                {key: flat[key] for key in CONTINUATION_KEYS} if "time_origin" in flat else None
            ),
            contact_method=flat.get("contact_method", "chord"),
        )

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
        preloads = [
            dataclasses.replace(p, i=int(new[p.i]), j=p.j if p.wall else int(new[p.j]))
            for p in self.preloads
            if not drop[p.i] and (p.wall or not drop[p.j])
        ]
        refs = {
            name: None if getattr(self, name) is None else getattr(self, name)[keep]
            for name in ("reference_position", "reference_angle")
        }
        return self.replace(particles=[self.particles[k] for k in keep], preloads=preloads, **refs)

    def bond(self, which: Iterable[int] | Sequence[bool] | Callable[[Particle], bool]) -> Scene:
        """A copy with some grains bonded to the base (selected as for `remove`): they
        keep their place, lose their velocity, and their preloads with walls and with
        other bonded grains (pairs the kernel never tests)."""
        chosen = self._selected(which)
        particles = [
            dataclasses.replace(p, bonded=True, vx=0.0, vy=0.0, omega=0.0) if c else p
            for p, c in zip(self.particles, chosen)
        ]
        preloads = [
            p
            for p in self.preloads
            if not (particles[p.i].bonded and (p.wall or particles[p.j].bonded))
        ]
        return self.replace(particles=particles, preloads=preloads)

    # --- checks and files ----------------------------------------------------------

    def check(self) -> list[Finding]:
        """The findings of DESIGN.md section 5 (time step, frequencies, overlaps,
        walls), most severe first; see `deem.checks`."""
        from deem.checks import check

        return check(self)

    def to_dict(self) -> dict[str, Any]:
        """The scene as plain data (the content of a scene file, `deem.files`)."""
        from deem.files import scene_to_dict

        return scene_to_dict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Scene:
        """The scene of `to_dict` data; unknown keys are refused, naming the key."""
        from deem.files import scene_from_dict

        return scene_from_dict(data)

    def save(self, path: str | PathLike[str]) -> None:
        """Write the scene to ``path``: TOML for ``.toml``, JSON for ``.json``. The file
        is written to a temporary name and renamed, so a crash leaves the old one."""
        from deem.files import save_scene

        save_scene(self, path)

    @classmethod
    def load(cls, path: str | PathLike[str]) -> Scene:
        """Read a scene file written by `save` (or by hand; see `deem.files`)."""
        from deem.files import load_scene

        return load_scene(path)
