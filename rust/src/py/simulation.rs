//! `_core.Simulation`: a `Simulation` handle for Python (docs/core-interface.md).

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use super::convert::{scene_from_flat, scene_to_flat};
use crate::error::DeemError;
use crate::simulation::Simulation;
use crate::stats::{
    Column, ContactRecords, EnergyRecords, MicroRecords, ParticleRecords, Records, Region,
    WallRecords,
};

/// A scene being stepped in Rust.
#[pyclass(name = "Simulation", module = "deem._core")]
pub struct PySimulation {
    sim: Simulation,
}

/// The columns from entry `start` on, as a dict of numpy arrays.
fn columns<'py>(
    py: Python<'py>,
    columns: &[(&'static str, Column<'_>)],
    start: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, column) in columns {
        let from = start.min(column.len());
        match column {
            Column::Real(v) => d.set_item(name, v[from..].to_vec().into_pyarray(py))?,
            Column::Count(v) => d.set_item(name, v[from..].to_vec().into_pyarray(py))?,
            Column::Index(v) => d.set_item(name, v[from..].to_vec().into_pyarray(py))?,
            Column::Flag(v) => d.set_item(name, v[from..].to_vec().into_pyarray(py))?,
        }
    }
    Ok(d)
}

#[pymethods]
impl PySimulation {
    /// Builds the world of the flat scene dict on `threads` threads (None: the
    /// `RAYON_NUM_THREADS` environment variable, else every core).
    #[new]
    #[pyo3(signature = (flat, threads=None))]
    fn new(py: Python<'_>, flat: &Bound<'_, PyDict>, threads: Option<i64>) -> PyResult<Self> {
        let spec = scene_from_flat(flat)?;
        let threads = match threads {
            None => None,
            Some(t) if t >= 1 => Some(t as usize),
            Some(t) => return Err(DeemError::invalid("threads", "must be >= 1", t).into()),
        };
        let sim = py.detach(|| Simulation::new(&spec, threads))?;
        Ok(PySimulation { sim })
    }

    /// Steps `steps` times without the GIL; records every `record_every` steps,
    /// particle snapshots every `particle_every`, contact snapshots every
    /// `contact_every` (0: never).
    #[pyo3(signature = (steps, record_every, particle_every=0, contact_every=0))]
    fn run(
        &mut self,
        py: Python<'_>,
        steps: u64,
        record_every: u64,
        particle_every: u64,
        contact_every: u64,
    ) -> PyResult<()> {
        let sim = &mut self.sim;
        sim.contact_every(contact_every);
        py.detach(|| sim.run(steps, record_every, particle_every))?;
        Ok(())
    }

    /// Sets every grain's velocity and angular velocity to zero (`Simulation::zero_velocities`).
    fn zero_velocities(&mut self, py: Python<'_>) -> PyResult<()> {
        let sim = &mut self.sim;
        py.detach(|| sim.zero_velocities())?;
        Ok(())
    }

    /// Takes the micromechanics columns at every record (`MicroRecords`), with the
    /// stress of `region`, `(x_min, x_max, y_min, y_max)` [m], if given; before the
    /// first run only.
    #[pyo3(signature = (region=None))]
    fn micromechanics(&mut self, region: Option<(f64, f64, f64, f64)>) -> PyResult<()> {
        let region = match region {
            Some((x0, x1, y0, y1)) => Some(Region::new([x0, x1], [y0, y1])?),
            None => None,
        };
        self.sim.micromechanics(region)?;
        Ok(())
    }

    /// The records from record `start` on: `dict[str, np.ndarray]`, one entry per record
    /// (with the micromechanics columns if asked for).
    #[pyo3(signature = (start=0))]
    fn records<'py>(&self, py: Python<'py>, start: usize) -> PyResult<Bound<'py, PyDict>> {
        let records = self.sim.records();
        let d = columns(py, &records.columns(), start)?;
        if let Some(micro) = self.sim.micro_records() {
            d.update(columns(py, &micro.columns(), start)?.as_mapping())?;
        }
        if self.sim.world.energy.is_some() {
            d.update(columns(py, &records.energy.columns(), start)?.as_mapping())?;
            if self.sim.world.fluid.is_some() {
                let liquid = records.energy.liquid_columns();
                d.update(columns(py, &liquid, start)?.as_mapping())?;
            }
        }
        Ok(d)
    }

    /// The contact snapshots from row `start` on, long form: `dict[str, np.ndarray]`.
    #[pyo3(signature = (start=0))]
    fn contact_records<'py>(&self, py: Python<'py>, start: usize) -> PyResult<Bound<'py, PyDict>> {
        columns(py, &self.sim.contact_records().columns(), start)
    }

    /// The number of contact snapshot rows so far.
    #[getter]
    fn contact_rows(&self) -> usize {
        self.sim.contact_records().len()
    }

    /// The particle snapshots from row `start` on, long form: `dict[str, np.ndarray]`.
    #[pyo3(signature = (start=0))]
    fn particle_records<'py>(&self, py: Python<'py>, start: usize) -> PyResult<Bound<'py, PyDict>> {
        columns(py, &self.sim.particle_records().columns(), start)
    }

    /// The walls' records from row `start` on, long form (none unless the walls move).
    #[pyo3(signature = (start=0))]
    fn wall_records<'py>(&self, py: Python<'py>, start: usize) -> PyResult<Bound<'py, PyDict>> {
        columns(py, &self.sim.wall_records().columns(), start)
    }

    /// The number of wall record rows so far.
    #[getter]
    fn wall_rows(&self) -> usize {
        self.sim.wall_records().len()
    }

    /// The current state as a flat scene dict, contact history included.
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        scene_to_flat(py, &self.sim.state())
    }

    /// The number of records taken so far.
    #[getter]
    fn record_count(&self) -> usize {
        self.sim.records().len()
    }

    /// The number of particle snapshot rows so far.
    #[getter]
    fn particle_rows(&self) -> usize {
        self.sim.particle_records().len()
    }

    /// Simulated time [s].
    #[getter]
    fn time(&self) -> f64 {
        self.sim.world.time
    }

    /// Step counter.
    #[getter]
    fn step(&self) -> u64 {
        self.sim.world.step
    }

    /// Threads the step uses.
    #[getter]
    fn threads(&self) -> usize {
        self.sim.world.threads()
    }
}

/// The names of `columns`, as a tuple.
fn names<'py>(
    py: Python<'py>,
    columns: &[(&'static str, Column<'_>)],
) -> PyResult<Bound<'py, PyTuple>> {
    PyTuple::new(py, columns.iter().map(|(name, _)| *name))
}

/// Adds `Simulation` and the record columns' names to `_core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("RECORD_COLUMNS", names(py, &Records::default().columns())?)?;
    m.add(
        "ENERGY_COLUMNS",
        names(py, &EnergyRecords::default().columns())?,
    )?;
    m.add(
        "LIQUID_ENERGY_COLUMNS",
        names(py, &EnergyRecords::default().liquid_columns())?,
    )?;
    m.add(
        "PARTICLE_COLUMNS",
        names(py, &ParticleRecords::default().columns())?,
    )?;
    m.add(
        "CONTACT_COLUMNS",
        names(py, &ContactRecords::default().columns())?,
    )?;
    let region = Region::new([0.0, 1.0], [0.0, 1.0])?;
    m.add(
        "MICROMECHANICS_COLUMNS",
        names(py, &MicroRecords::new(Some(region)).columns())?,
    )?;
    m.add(
        "WALL_COLUMNS",
        names(py, &WallRecords::default().columns())?,
    )?;
    m.add_class::<PySimulation>()
}
