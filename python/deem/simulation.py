"""`Simulation`: a scene stepping in the Rust kernel, and the `Result` tables it records.

The whole stepping loop runs in Rust without the GIL (docs/core-interface.md). Python
sees the run between chunks of steps of about a fifth of a second each: the progress
bar updates there, and Ctrl-C stops the run there, keeping every record.
"""

from __future__ import annotations

import math
import sys
import time as clock
from collections.abc import Callable
from dataclasses import dataclass, field
from numbers import Real
from os import PathLike
from pathlib import Path
from typing import TextIO

import polars as pl

from deem import _core, movie, paraview, reprs, tables, watch
from deem._core import DeemError
from deem._formats import atomic_write
from deem._validate import threads as thread_count
from deem.contacts import Region
from deem.scenario import Scene

# Wall-clock length of one chunk of steps [s]: how often the progress bar, the user's
# callback and Ctrl-C get their turn.
CHUNK_SECONDS = 0.2


@dataclass(frozen=True, eq=False)  # compare tables with DataFrame.equals
class Result:
    """What a run recorded.

    Attributes:
        steps: one row per record, columns `deem.tables.STEPS` (time, base acceleration,
            amplitude, U_ov, Phi_ov, kinetic energies, contacts, sliding contacts, area
            and area ratio).
            With ``micromechanics`` asked for, also `deem.tables.MICROMECHANICS`
            (coordination, sliding fraction, Love–Weber stress, fabric, forces) and a
            region's stress (docs/contacts.md); `deem.tables.ENERGY` after them when
            the scene accounts for energy.
        particles: long form, one row per particle per snapshot, columns
            `deem.tables.PARTICLES` (empty when no snapshots were asked for).
        scene: the scene the simulation started from.
        contacts: long form, one row per touching pair per contact snapshot, columns
            `deem.tables.CONTACTS` (empty when none were asked for: ``contacts_every``).
        walls: long form, one row per wall per record, columns `deem.tables.WALLS`
            (position, velocity, the grains' force), in a scene with moving walls
            (empty otherwise).
    """

    steps: pl.DataFrame
    particles: pl.DataFrame
    scene: Scene
    contacts: pl.DataFrame = field(default_factory=lambda: tables.empty(tables.CONTACTS))
    walls: pl.DataFrame = field(default_factory=lambda: tables.empty(tables.WALLS))

    def __repr__(self) -> str:
        """The records and snapshots counted, the last record, the columns and the
        warnings (`deem.reprs`)."""
        return reprs.result_text(self)

    def _repr_html_(self) -> str:
        """`__repr__` as a table, for notebooks."""
        return reprs.result_html(self)

    @property
    def warnings(self) -> list[watch.RunWarning]:
        """What the records show to be wrong (`deem.watch`): a contact deeper than a
        tenth of its pair's minor semi-axis, the energy of an unshaken scene rising."""
        return watch.warnings(self.steps, self.particles, self.scene)

    def animate(
        self,
        path: str | PathLike[str],
        *,
        color_by: str = "displacement",
        fps: float = 20.0,
        every: int = 1,
        cmap: str | None = None,
        limits: tuple[float, float] | None = None,
        dpi: float = 100.0,
    ) -> Path:
        """Write a movie of the particle snapshots, an MP4 or a GIF by the path's suffix:
        the grains' true shapes coloured by ``color_by`` (``"displacement"``,
        ``"rotation"``, ``"speed"`` or a numeric column of `particles`), the walls, the
        base acceleration and the time; `deem.movie.animate` tells the rest. Returns the
        path."""
        return movie.animate(
            self, path, color_by=color_by, fps=fps, every=every, cmap=cmap, limits=limits, dpi=dpi
        )

    def to_paraview(
        self, directory: str | PathLike[str], *, every: int = 1, thickness: float | None = None
    ) -> Path:
        """Write the particle snapshots as a ParaView time series into ``directory``:
        ``grains.pvd`` with one ``.vtu`` per snapshot (per-grain fields and a shape
        tensor for the Tensor Glyph filter), ``walls.vtu`` and, with contact snapshots,
        ``contacts.pvd`` (the contact network as lines carrying the forces);
        `deem.paraview.write` tells the rest. Returns the path of ``grains.pvd``."""
        return paraview.write(self, directory, every=every, thickness=thickness)

    def save(self, directory: str | PathLike[str]) -> Path:
        """Write ``steps.parquet``, ``particles.parquet``, ``scene.json``, if there are
        contact snapshots ``contacts.parquet``, and ``walls.parquet`` if the walls moved
        (removing either if a previous save left one), into ``directory`` (created if needed), each
        atomically. Returns the directory."""
        directory = Path(directory)
        directory.mkdir(parents=True, exist_ok=True)
        atomic_write(directory / "steps.parquet", self.steps.write_parquet)
        atomic_write(directory / "particles.parquet", self.particles.write_parquet)
        for name, frame in (("contacts", self.contacts), ("walls", self.walls)):
            if frame.height:
                atomic_write(directory / f"{name}.parquet", frame.write_parquet)
            else:
                (directory / f"{name}.parquet").unlink(missing_ok=True)
        self.scene.save(directory / "scene.json")
        return directory

    @classmethod
    def load(cls, directory: str | PathLike[str]) -> Result:
        """Read a result written by `save`; a missing or damaged file is refused (but
        for ``contacts.parquet`` and ``walls.parquet``, which a result without contact
        snapshots or moving walls does not have: those tables are then empty)."""
        directory = Path(directory)
        scene = Scene.load(directory / "scene.json")
        steps = [
            tables.steps_columns(m, r, scene.energy, scene.fluid is not None)
            for m, r in ((False, False), (True, False), (True, True))
        ]
        frames = {}
        for name, layouts in (
            ("steps", steps),
            ("particles", [tables.PARTICLES]),
            ("contacts", [tables.CONTACTS]),
            ("walls", [tables.WALLS]),
        ):
            path = directory / f"{name}.parquet"
            if name in ("contacts", "walls") and not path.exists():
                frames[name] = tables.empty(layouts[0])
                continue
            try:
                frame = pl.read_parquet(path)
            except (OSError, pl.exceptions.PolarsError) as error:
                raise ValueError(f"{path}: not a readable parquet table ({error})") from None
            if all(frame.schema != tables.schema(columns) for columns in layouts):
                raise ValueError(f"{path}: columns {frame.schema} are not the {name} table's")
            frames[name] = frame
        return cls(frames["steps"], frames["particles"], scene, frames["contacts"], frames["walls"])


class ProgressBar:
    """A one-line progress bar on stderr: steps, simulated time, current amplitude, rate.

    On a terminal it redraws in place at most ten times a second; elsewhere (a log
    file) it writes a line at every tenth of the run.
    """

    def __init__(self, first_step: int, last_step: int, stream: TextIO | None = None) -> None:
        self.first, self.last = first_step, last_step
        self.stream = stream if stream is not None else sys.stderr
        self.tty = self.stream.isatty()
        self.started = clock.perf_counter()
        self.shown = -math.inf
        self.tenth = -1

    def update(self, step: int, time: float, amplitude: float) -> None:
        """Show the state after ``step``."""
        now = clock.perf_counter()
        done = (step - self.first) / max(self.last - self.first, 1)
        if self.tty:
            if now - self.shown < 0.1 and step < self.last:
                return
        elif int(10 * done) == self.tenth:
            return
        self.shown, self.tenth = now, int(10 * done)
        elapsed = now - self.started
        rate = (step - self.first) / elapsed if elapsed > 0 else 0.0
        eta = (self.last - step) / rate if rate > 0 else math.inf
        bar = "#" * int(20 * done) + "-" * (20 - int(20 * done))
        line = (
            f"{100 * done:5.1f}% [{bar}] step {step}/{self.last}  t = {time:.4g} s  "
            f"amplitude {amplitude:.3g} m/s^2  {rate:,.0f} steps/s  "
            f"eta {hms(eta)}"
        )
        self.stream.write(f"\r{line}\x1b[K" if self.tty else line + "\n")
        self.stream.flush()

    def close(self, note: str = "") -> None:
        """End the line (with ``note``, e.g. why the run stopped)."""
        if self.tty:
            self.stream.write("\n")
        if note:
            self.stream.write(note + "\n")
        self.stream.flush()


def hms(seconds: float) -> str:
    """``seconds`` as ``h:mm:ss`` (``?`` when not finite)."""
    if not math.isfinite(seconds):
        return "?"
    seconds = int(seconds)
    return f"{seconds // 3600}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"


class Simulation:
    """A scene stepping in the Rust kernel.

    Args:
        scene: what to simulate. Its check (`Scene.check`) runs first and its errors are
            refused.
        threads: worker threads, at most 4 times ``os.cpu_count()``; None takes
            ``RAYON_NUM_THREADS`` or all cores. Results are the same for every thread
            count.
        check: run the scene check (turn off only to study what the kernel does with a
            broken scene).
        micromechanics: add the micromechanics columns to every record of
            ``Result.steps`` (`deem.tables.MICROMECHANICS`: mechanical coordination,
            sliding fraction, Love–Weber stress of the assembly, fabric tensor and its
            anisotropy, mean and largest normal force); a `deem.Region` adds the stress
            of the grains in it too. They cost one pass over the pairs per record and
            nothing per step; docs/contacts.md defines them.

    Raises:
        DeemError: the scene check found errors, or the kernel refused the scene.

    >>> import deem
    >>> scene = deem.Scene(particles=[deem.Disk(0.0, 0.0099, r=0.01)], walls=[deem.Wall()],
    ...                    material=deem.Material.konagai1996(), dt=1e-4)
    >>> result = deem.Simulation(scene).run(0.1, record_every=0.01, progress=False)
    >>> result.steps.height
    11
    """

    def __init__(
        self,
        scene: Scene,
        threads: int | None = None,
        *,
        check: bool = True,
        micromechanics: bool | Region = False,
    ) -> None:
        if not isinstance(scene, Scene):
            raise TypeError(f"scene must be a deem.Scene, got {scene!r}")
        if not isinstance(micromechanics, bool | Region):
            raise TypeError(
                f"micromechanics must be True, False or a deem.Region, got {micromechanics!r}"
            )
        if check:
            errors = [f for f in scene.check() if f.severity == "error"]
            if errors:
                raise DeemError("the scene check failed:\n" + "\n".join(f"  {f}" for f in errors))
        self._scene = scene
        self._core = _core.Simulation(scene.to_flat(), thread_count(threads))
        region = micromechanics if isinstance(micromechanics, Region) else None
        if micromechanics is not False:
            self._core.micromechanics(None if region is None else (*region.x, *region.y))
        self._steps_columns = tables.steps_columns(
            micromechanics is not False, region is not None, scene.energy, scene.fluid is not None
        )
        # The records, particle rows and contact rows earlier calls of `run` returned.
        self._taken = (0, 0, 0)

    @property
    def scene(self) -> Scene:
        """The scene the simulation started from."""
        return self._scene

    @property
    def threads(self) -> int:
        """Threads the step uses."""
        return self._core.threads

    @property
    def time(self) -> float:
        """Simulated time [s] (the excitation clock)."""
        return self._core.time

    @property
    def step(self) -> int:
        """Steps taken (counted from the scene's ``step``)."""
        return self._core.step

    def _steps(self, name: str, seconds: object) -> int:
        if isinstance(seconds, bool) or not isinstance(seconds, Real):
            raise TypeError(f"run.{name} must be a real number of seconds, got {seconds!r}")
        steps = round(float(seconds) / self._scene.dt) if math.isfinite(seconds) else 0
        if not (math.isfinite(seconds) and steps >= 1):
            raise ValueError(
                f"run.{name} must be finite and at least one time step "
                f"(dt = {self._scene.dt} s), got {seconds}"
            )
        return steps

    def run(
        self,
        duration: float,
        record_every: float,
        particles_every: float | None = None,
        *,
        contacts_every: float | None = None,
        progress: bool | ProgressBar = True,
        callback: Callable[[int, float, float], None] | None = None,
    ) -> Result:
        """Step for ``duration`` seconds; calling it again continues from where it stopped.

        Times are rounded to whole steps. Records are taken at every step that is a
        multiple of the record period, and once at the very start of the simulation.

        Args:
            duration: simulated time to run [s].
            record_every: period of the step records [s].
            particles_every: period of the per-particle snapshots [s]; None for none.
            contacts_every: period of the contact snapshots (``Result.contacts``: every
                touching pair with its point, normal, overlap and forces) [s]; None for
                none. The first is taken before the first step (except in a simulation
                of a continued scene, whose first state carries no pair forces).
            progress: show a progress bar on stderr (or update this `ProgressBar`).
            callback: called as ``callback(step, time, amplitude)`` between chunks of
                steps (about five times a second) and at the end; an exception it
                raises stops the run.

        Returns:
            The records taken since the last call that returned: this call's, the first
            call's with the record at the start of the simulation, and after a call
            stopped by an exception those it took too; `result` holds every record. The
            warnings of every record so far (`Result.warnings`) are shown under the
            progress bar it draws.

        Raises:
            KeyboardInterrupt: Ctrl-C (or the callback) stopped the run; the records up
                to there are kept in `result`, the state in `state`.
            UnstableError: the state went non-finite; records up to it are kept.
        """
        steps = self._steps("duration", duration)
        every = self._steps("record_every", record_every)
        snapshots = (
            0 if particles_every is None else self._steps("particles_every", particles_every)
        )
        contacts = 0 if contacts_every is None else self._steps("contacts_every", contacts_every)
        bar = progress if isinstance(progress, ProgressBar) else None
        if progress is True:
            bar = ProgressBar(self.step, self.step + steps)
        excitation = self._scene.excitation
        chunk, left = 10, steps
        note = ""
        try:
            while left > 0:
                n = min(chunk, left)
                started = clock.perf_counter()
                self._core.run(n, every, snapshots, contacts)
                elapsed = clock.perf_counter() - started
                left -= n
                # Aim the next chunk at CHUNK_SECONDS, growing at most fourfold.
                chunk = max(1, min(4 * n, int(n * CHUNK_SECONDS / max(elapsed, 1e-9))))
                amplitude = float(excitation.current_amplitude(self.time))
                if bar is not None:
                    bar.update(self.step, self.time, amplitude)
                if callback is not None:
                    callback(self.step, self.time, amplitude)
        except KeyboardInterrupt:
            note = f"interrupted at step {self.step} (t = {self.time:.6g} s); records kept"
            raise
        except _core.UnstableError as error:
            note = f"stopped: {error}"
            raise
        finally:
            if bar is not None and bar is not progress:
                warned = "\n".join(str(w) for w in self.result().warnings)
                bar.close("\n".join(part for part in (note, warned) if part))
            elif bar is not None and note:
                bar.close(note)
        core = self._core
        taken, self._taken = self._taken, (core.record_count, core.particle_rows, core.contact_rows)
        return self._records(*taken)

    def result(self) -> Result:
        """Every record taken so far, as tables."""
        return self._records(0, 0, 0)

    def _records(self, start: int, row: int, contact_row: int) -> Result:
        """The records from record ``start``, particle row ``row`` and contact row
        ``contact_row`` on."""
        particles = self._core.particle_records(row)
        # A scene with moving walls records a row per wall at every record.
        walls = len(self._scene.walls) if self._core.wall_rows else 0
        return Result(
            steps=tables.frame(self._steps_columns, self._core.records(start)),
            particles=tables.frame(tables.PARTICLES, particles),
            scene=self._scene,
            contacts=tables.frame(tables.CONTACTS, self._core.contact_records(contact_row)),
            walls=tables.frame(tables.WALLS, self._core.wall_records(start * walls)),
        )

    def zero_velocities(self) -> None:
        """Set every grain's velocity and angular velocity to zero, keeping positions,
        angles, contact springs, the clock and the records: the run goes on exactly as a
        new simulation of that state would."""
        self._core.zero_velocities()

    def state(self) -> Scene:
        """The current state as a scene (positions, velocities, angles, contact history,
        the clock and the displacement references), to continue, edit or save.
        ``sim.state().rezero()`` starts a new experiment from it."""
        return Scene.from_flat(self._core.state())
