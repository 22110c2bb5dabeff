"""The result tables: column names, dtypes and units in one place, and the conversion of
the kernel's columnar records (docs/core-interface.md) into polars DataFrames."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import polars as pl


@dataclass(frozen=True)
class Column:
    """One column of a result table.

    Args:
        name: column name (as the kernel's record key).
        dtype: polars dtype.
        unit: SI unit, ``"-"`` for dimensionless counts and ratios.
        description: what it holds.
    """

    name: str
    dtype: type[pl.DataType]
    unit: str
    description: str


STEPS = (
    Column("time", pl.Float64, "s", "simulated time of the record"),
    Column("base_acceleration_x", pl.Float64, "m/s^2", "base acceleration ub''(t), x"),
    Column("base_acceleration_y", pl.Float64, "m/s^2", "base acceleration ub''(t), y"),
    Column("amplitude", pl.Float64, "m/s^2", "current amplitude of the excitation"),
    Column("u_ov", pl.Float64, "m", "U_ov = sum over free grains of |displacement|"),
    Column("phi_ov", pl.Float64, "rad", "Phi_ov = sum over free grains of |rotation|"),
    Column("kinetic_translational", pl.Float64, "J/m", "translational kinetic energy"),
    Column("kinetic_rotational", pl.Float64, "J/m", "rotational kinetic energy"),
    Column("contacts", pl.Int64, "-", "contacts (pairs and walls) with overlap > 0"),
    Column("sliding_contacts", pl.Int64, "-", "contacts at the Coulomb limit"),
    Column(
        "four_crossing_contacts",
        pl.Int64,
        "-",
        "ellipse contacts whose boundaries cross four times (overlap far too deep)",
    ),
    Column("area", pl.Float64, "m^2", "area under the assembly's upper envelope"),
    Column("area_ratio", pl.Float64, "-", "area over the area at the reference state"),
    Column(
        "potential_energy",
        pl.Float64,
        "J/m",
        "gravitational potential energy of the free grains from their reference positions",
    ),
    Column("elastic_energy", pl.Float64, "J/m", "energy held by the contact springs"),
    Column(
        "max_overlap_ratio",
        pl.Float64,
        "-",
        "deepest overlap over the smaller minor semi-axis of its pair (0: no contact)",
    ),
    Column("deepest_i", pl.Int64, "-", "that contact's first grain (-1: no contact)"),
    Column("deepest_j", pl.Int64, "-", "its other grain, or n + k for wall k (-1: no contact)"),
)
"""Columns of ``Result.steps``, one row per record (docs/design.md section 6)."""

ENERGY = (
    Column("normal_elastic_energy", pl.Float64, "J/m", "energy of the normal springs"),
    Column("tangential_elastic_energy", pl.Float64, "J/m", "energy of the tangential springs"),
    Column("base_work", pl.Float64, "J/m", "work of the base on the free grains (base frame)"),
    Column("wall_work", pl.Float64, "J/m", "work of the moving walls on the free grains"),
    Column("normal_dashpot_dissipation", pl.Float64, "J/m", "dissipated by the normal dashpots"),
    Column(
        "tangential_dashpot_dissipation",
        pl.Float64,
        "J/m",
        "dissipated by the tangential dashpots",
    ),
    Column("friction_dissipation", pl.Float64, "J/m", "dissipated by Coulomb friction"),
)
"""Columns ``Result.steps`` adds after `STEPS` when the scene accounts for energy
(``Scene(energy=True)``; cumulative from the start of the accounting, docs/design.md
section 9)."""

LIQUID_ENERGY = (
    Column(
        "fluid_work",
        pl.Float64,
        "J/m",
        "work of the liquid on the free grains (base frame): its push, the buoyant share of "
        "the base's work, the added mass's and the drag's work from the liquid's motion",
    ),
    Column(
        "drag_dissipation",
        pl.Float64,
        "J/m",
        "dissipated by the drag, linear, form and rotational (hindered or not)",
    ),
)
"""Columns ``Result.steps`` adds after `ENERGY` when a scene under a liquid accounts for
energy (``Scene(fluid=..., energy=True)``; docs/design.md section 16)."""


PARTICLES = (
    Column("time", pl.Float64, "s", "simulated time of the snapshot"),
    Column("id", pl.UInt32, "-", "index of the particle in the scene"),
    Column("x", pl.Float64, "m", "center, x"),
    Column("y", pl.Float64, "m", "center, y"),
    Column("angle", pl.Float64, "rad", "orientation, unwrapped"),
    Column("ux", pl.Float64, "m", "displacement from the reference position, x"),
    Column("uy", pl.Float64, "m", "displacement from the reference position, y"),
    Column("rotation", pl.Float64, "rad", "rotation from the reference angle"),
    Column("vx", pl.Float64, "m/s", "velocity, x"),
    Column("vy", pl.Float64, "m/s", "velocity, y"),
    Column("omega", pl.Float64, "rad/s", "angular velocity"),
)
"""Columns of ``Result.particles``, long form: one row per particle per snapshot."""

CONTACTS = (
    Column("time", pl.Float64, "s", "simulated time of the snapshot"),
    Column("i", pl.UInt32, "-", "first grain (the lower index)"),
    Column("j", pl.UInt32, "-", "other grain, or n + k for wall k (n grains in the scene)"),
    Column("x", pl.Float64, "m", "contact point, x"),
    Column("y", pl.Float64, "m", "contact point, y"),
    Column("nx", pl.Float64, "-", "unit contact normal from i to j, x"),
    Column("ny", pl.Float64, "-", "unit contact normal from i to j, y"),
    Column("overlap", pl.Float64, "m", "overlap of the two shapes"),
    Column("fx", pl.Float64, "N", "contact force on j, x (-fx on i)"),
    Column("fy", pl.Float64, "N", "contact force on j, y (-fy on i)"),
    Column("normal_force", pl.Float64, "N", "force on j along the normal, >= 0"),
    Column("tangential_force", pl.Float64, "N", "force on j along perp(normal) = (-ny, nx)"),
    Column("sliding", pl.Boolean, "-", "held at the Coulomb cap |F_t| = mu F_n"),
    Column("bonded", pl.Boolean, "-", "one of the two grains is bonded to the base"),
)
"""Columns of ``Result.contacts``, long form: one row per touching pair per snapshot
(docs/contacts.md)."""

MICROMECHANICS = (
    Column("coordination", pl.Float64, "-", "mechanical coordination number, rattlers excluded"),
    Column("rattlers", pl.Int64, "-", "free grains with fewer than two contacts"),
    Column("sliding_fraction", pl.Float64, "-", "contacts at the Coulomb cap over contacts"),
    Column("stress_xx", pl.Float64, "N/m", "Love-Weber mean stress of the assembly, xx"),
    Column("stress_xy", pl.Float64, "N/m", "Love-Weber mean stress of the assembly, xy"),
    Column("stress_yx", pl.Float64, "N/m", "Love-Weber mean stress of the assembly, yx"),
    Column("stress_yy", pl.Float64, "N/m", "Love-Weber mean stress of the assembly, yy"),
    Column("fabric_xx", pl.Float64, "-", "fabric tensor of the grain-grain normals, xx"),
    Column("fabric_xy", pl.Float64, "-", "fabric tensor of the grain-grain normals, xy"),
    Column("fabric_yy", pl.Float64, "-", "fabric tensor of the grain-grain normals, yy"),
    Column("fabric_anisotropy", pl.Float64, "-", "a = 2 (lambda_1 - lambda_2) of the fabric"),
    Column("fabric_direction", pl.Float64, "rad", "major principal direction of the fabric"),
    Column("mean_normal_force", pl.Float64, "N", "mean normal force of the contacts"),
    Column("max_normal_force", pl.Float64, "N", "largest normal force of the contacts"),
)
"""Columns a `Simulation` asked for ``micromechanics`` adds to ``Result.steps``
(docs/contacts.md); the region's stress (`REGION_STRESS`) follows the assembly's."""

REGION_STRESS = tuple(
    Column(f"region_{c.name}", pl.Float64, "N/m", c.description.replace("assembly", "region"))
    for c in MICROMECHANICS
    if c.name.startswith("stress_")
)
"""The stress of the region of a `Simulation`'s ``micromechanics=deem.Region(...)``."""


def steps_columns(
    micromechanics: bool = False,
    region: bool = False,
    energy: bool = False,
    liquid: bool = False,
) -> tuple[Column, ...]:
    """The columns of ``Result.steps``: `STEPS`, with the micromechanics if asked for and
    the region's stress after the assembly's if a region was given, in the kernel's
    order (``_core.RECORD_COLUMNS`` then ``_core.MICROMECHANICS_COLUMNS``), then
    `ENERGY` for a scene that accounts for energy, and `LIQUID_ENERGY` after it for one
    under a liquid (``liquid``)."""
    extra: tuple[Column, ...] = ()
    if micromechanics:
        names = [c.name for c in MICROMECHANICS]
        last = names.index("stress_yy") + 1
        extra = MICROMECHANICS[:last] + (REGION_STRESS if region else ()) + MICROMECHANICS[last:]
    liquid_energy = LIQUID_ENERGY if energy and liquid else ()
    return STEPS + extra + (ENERGY + liquid_energy if energy else ())


WALLS = (
    Column("time", pl.Float64, "s", "simulated time of the record"),
    Column("wall", pl.UInt32, "-", "index of the wall in the scene"),
    Column("x", pl.Float64, "m", "the wall's point, x"),
    Column("y", pl.Float64, "m", "the wall's point, y"),
    Column("vx", pl.Float64, "m/s", "the wall's velocity over the next step, x"),
    Column("vy", pl.Float64, "m/s", "the wall's velocity over the next step, y"),
    Column("force_x", pl.Float64, "N/m", "the grains' force on the wall, x"),
    Column("force_y", pl.Float64, "N/m", "the grains' force on the wall, y"),
)
"""Columns of ``Result.walls``, long form: one row per wall per record, only in a scene
with moving walls (docs/walls.md)."""


def schema(columns: tuple[Column, ...]) -> pl.Schema:
    """The polars schema of a table."""
    return pl.Schema({c.name: c.dtype for c in columns})


def frame(columns: tuple[Column, ...], records: Mapping[str, np.ndarray]) -> pl.DataFrame:
    """A DataFrame of ``records`` (name -> 1-D array), in the order and dtypes of
    ``columns``; missing or unexpected columns, or ragged ones, are an error."""
    names = [c.name for c in columns]
    if set(records) != set(names):
        missing = sorted(set(names) - set(records))
        extra = sorted(set(records) - set(names))
        raise ValueError(f"records do not match the table schema: missing {missing}, extra {extra}")
    lengths = {name: np.shape(records[name]) for name in names}
    if len({shape for shape in lengths.values()}) > 1 or any(len(s) != 1 for s in lengths.values()):
        raise ValueError(f"records must be 1-D columns of equal length, got shapes {lengths}")
    return pl.DataFrame(
        [pl.Series(c.name, np.asarray(records[c.name]), dtype=c.dtype) for c in columns]
    )


def empty(columns: tuple[Column, ...]) -> pl.DataFrame:
    """A table with no rows."""
    return pl.DataFrame(schema=schema(columns))


def snapshots(
    particles: pl.DataFrame, count: int, columns: Sequence[str]
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The snapshot times [k] of a particle table (`PARTICLES`, long form) and each of
    ``columns`` as an array [k, count]: one row per snapshot, one column per particle
    id. A table with no snapshot, or a snapshot without every one of the ``count``
    particles, is refused."""
    if particles.height == 0:
        raise ValueError("the result has no particle snapshots: run with particles_every")
    rows = particles.sort("time", "id")
    times = rows["time"].unique(maintain_order=True).to_numpy()
    ids = rows["id"].to_numpy()
    if ids.size != times.size * count or np.any(ids.reshape(-1, count) != np.arange(count)):
        raise ValueError(f"every particle snapshot must hold each of the {count} particles once")
    return times, {name: rows[name].to_numpy().reshape(times.size, count) for name in columns}
