"""Typed stubs for the compiled extension ``deem._core``."""

import numpy as np
import numpy.typing as npt

__version__: str

RECORD_COLUMNS: tuple[str, ...]
"""The names of the step record columns, in order (``Simulation.records``)."""

PARTICLE_COLUMNS: tuple[str, ...]
"""The names of the particle snapshot columns, in order (``Simulation.particle_records``)."""

CONTACT_COLUMNS: tuple[str, ...]
"""The names of the contact snapshot columns, in order (``Simulation.contact_records``)."""

MICROMECHANICS_COLUMNS: tuple[str, ...]
"""The names of the micromechanics record columns with a region's, in order (those of a
``Simulation.micromechanics()`` without a region leave out the ``region_*`` ones)."""

EXCITATION_KEYS: dict[str, tuple[str, ...]]
"""The kinds of excitation and the keys of each in the flat scene dict, in order."""

CONTINUATION_KEYS: tuple[str, ...]
PERIODIC_CONTINUATION_KEY: str
"""The keys of a running simulation's exact state in the flat scene dict (all or none)."""
ROLLING_STIFFNESS: float
DASHPOTS: tuple[str, ...]
"""The velocity the contact dashpots read, by name (``Scene.dashpot``; the first is the default)."""
"""The factor of the rolling stiffness ``kr = ROLLING_STIFFNESS kn mu_r^2 R*^2`` (Ai 2011)."""

ENERGY_COLUMNS: tuple[str, ...]
"""The names of the energy accounting's record columns, after ``RECORD_COLUMNS``."""

LIQUID_ENERGY_COLUMNS: tuple[str, ...]
"""The names of the energy accounting's columns under a liquid, after ``ENERGY_COLUMNS``."""

ENERGY_CONTINUATION_KEYS: tuple[str, ...]
"""The keys the energy accounting adds to a continuation (both or neither)."""

WALL_KEYS: tuple[str, ...]
"""The keys of the walls' motion in the flat scene dict (all or none; docs/walls.md)."""

WALL_COLUMNS: tuple[str, ...]
"""The names of the wall record columns, in order (``Simulation.wall_records``)."""

FLUID_KEYS: tuple[str, ...]
"""The keys of the flat dict's ``fluid`` entry (docs/core-interface.md)."""

FLUID_MOTIONS: tuple[str, ...]
"""The names of ``fluid.motion``: ``still``, ``with_base``."""

FLUID_ADDED_MASS: tuple[str, ...]
"""The names of ``fluid.added_mass``: ``potential``, ``isotropic``."""

def hertz_damping_factor(restitution: float) -> float:
    """The factor ``alpha`` of the Hertz-Mindlin dashpots ``c = alpha sqrt(m* k)`` that
    gives ``restitution`` in (0, 1] (rust/src/law/hertz.rs); ValueError outside."""

def initial_contacts(flat: dict[str, object]) -> dict[str, npt.NDArray[np.generic]]:
    """Every pair the kernel tests at the start of the flat scene (its broadphase: two
    grains whose bounding circles come near, not both bonded; a free grain and a wall
    near it), sorted by ``(i, j)``: ``i``, ``j`` (uint32; ``j >= n`` is wall ``j - n``),
    ``status`` (int8, as ``contact_batch``) and ``overlap`` [m] (NaN unless touching).

    Raises:
        DeemError: a field breaks a rule.
    """

def cross_section_area(flat: dict[str, object]) -> float:
    """The cross-section area [m^2] of the flat scene's grains, as the first record of a
    simulation of it measures it (``area``).

    Raises:
        DeemError: a field breaks a rule.
    """

class DeemError(ValueError):
    """Bad input refused by deem's kernel; the message names the field, the rule and the value."""

def contact_batch(
    p_kind: str,
    p: npt.NDArray[np.float64],
    q_kind: str,
    q: npt.NDArray[np.float64],
    method: str = "chord",
) -> dict[str, npt.NDArray[np.generic]]:
    """Contact tests of the pairs ``(p[i], q[i])``, pairs of ellipses (or an ellipse and
    a disk) by ``method`` (``"chord"`` or ``"perram-wertheim"``); a side with one row is
    paired with every row of the other.

    Kinds and columns: ``"ellipse"`` (x, y, a, b, angle), ``"disk"`` (x, y, r),
    ``"wall"`` (point x, point y, normal x, normal y). Returns ``status`` (int8: 0
    separated, 1 touching, 2 contained), ``overlap`` [n], ``normal`` [n, 2], ``point``
    [n, 2], ``chord`` [n, 2, 2] and ``crossings`` (uint8) [n]; NaN (and 0 crossings)
    where there is no contact or no chord. Raises ``TypeError`` for two walls and
    ``DeemError`` for bad kinds, shapes, sizes or methods.
    """

class PanicException(BaseException):
    """A panic in the kernel (a bug: please report it), as pyo3 raises it. Not an
    ``Exception``: ``except Exception`` does not catch it."""

class UnstableError(RuntimeError):
    """A run went non-finite or reached a contained pair; the message names the step, the
    time and the particle. The records up to it are kept."""

class Simulation:
    """A scene being stepped in Rust (see ``docs/core-interface.md``).

    Args:
        flat: the flat scene dict (``Scene.to_flat()``): numpy arrays keyed as in
            ``docs/core-interface.md``.
        threads: threads for the step; ``None`` honours ``RAYON_NUM_THREADS``, else
            every core. Results are bit-identical for any count.

    Raises:
        DeemError: a field breaks a rule (the message names it and its value).
        UnstableError: a pair is contained at the start.
    """

    def __init__(self, flat: dict[str, object], threads: int | None = None) -> None: ...
    def run(
        self, steps: int, record_every: int, particle_every: int = 0, contact_every: int = 0
    ) -> None:
        """Steps ``steps`` times without the GIL.

        A record is taken after every step whose counter is a multiple of
        ``record_every`` (>= 1), a particle snapshot likewise every ``particle_every``
        steps and a contact snapshot every ``contact_every`` (0: never; the first
        snapshot before the first step, but for contacts in a simulation of a continued
        scene that has not stepped yet).

        Raises:
            DeemError: ``record_every`` is 0.
            UnstableError: the state went non-finite or a pair got contained.
        """

    def zero_velocities(self) -> None:
        """Sets every grain's velocity and angular velocity to zero, keeping positions,
        angles, contact history, clock and records; the run goes on exactly as a new
        simulation of that state would."""

    def records(self, start: int = 0) -> dict[str, npt.NDArray[np.generic]]:
        """The record columns (``RECORD_COLUMNS``) from record ``start`` on."""

    def particle_records(self, start: int = 0) -> dict[str, npt.NDArray[np.generic]]:
        """The particle snapshot columns (``PARTICLE_COLUMNS``) from row ``start`` on,
        long form."""

    def contact_records(self, start: int = 0) -> dict[str, npt.NDArray[np.generic]]:
        """The contact snapshot columns (``CONTACT_COLUMNS``) from row ``start`` on,
        long form."""

    def micromechanics(self, region: tuple[float, float, float, float] | None = None) -> None:
        """Adds the micromechanics columns (``MICROMECHANICS_COLUMNS``) to every record,
        with the stress of ``region`` ``(x_min, x_max, y_min, y_max)`` [m] if given.

        Raises:
            DeemError: called after the first run or twice, or a bad region.
        """

    @property
    def contact_rows(self) -> int:
        """The number of contact snapshot rows so far."""

    @property
    def record_count(self) -> int:
        """The number of records taken so far."""

    @property
    def particle_rows(self) -> int:
        """The number of particle snapshot rows so far."""

    def wall_records(self, start: int = 0) -> dict[str, npt.NDArray[np.generic]]:
        """The wall record columns (``WALL_COLUMNS``) from row ``start`` on, long form:
        a row per wall per record, in a scene with moving walls only."""

    @property
    def wall_rows(self) -> int:
        """The number of wall record rows so far."""

    def state(self) -> dict[str, object]:
        """The current state as a flat scene dict (every key, contact history and
        reference state and continuation included); ``Simulation(sim.state())`` continues
        the run bit for bit."""

    @property
    def time(self) -> float:
        """Simulated time [s]."""

    @property
    def step(self) -> int:
        """Step counter."""

    @property
    def threads(self) -> int:
        """Threads the step uses."""
