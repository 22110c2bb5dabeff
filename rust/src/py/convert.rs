//! The flat scene dict of docs/core-interface.md, both ways: numpy arrays in a dict to
//! a `SceneSpec`, and a `SceneSpec` back to the same dict.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyDictMethods};

use crate::contact::ContactMethod;
use crate::error::DeemError;
use crate::excitation::{Excitation, Tilt, KINDS};
use crate::law::Material;
use crate::math::Vector;
use crate::shape::ShapeKind;
use crate::world::energy::EnergyTotals;
use crate::world::fluid::{AddedMass, FluidMotion, FluidSpec, ADDED_MASS, FLUID_KEYS, MOTIONS};
use crate::world::pairs::Dashpot;
use crate::world::spec::{
    ContactState, Continuation, EnergyContinuation, HistorySpec, ParticleSpec, Periodic, SceneSpec,
    WallSpec,
};

fn missing(key: &str) -> DeemError {
    DeemError::InvalidInput(format!("{key} is missing from the scene dict"))
}

/// `dict[key]` as a contiguous numpy array of `dtype`, its values and its shape.
fn array<'py, T: numpy::Element + Copy>(
    dict: &Bound<'py, PyDict>,
    key: &str,
    dtype: &str,
    field: &str,
) -> PyResult<Option<(Vec<T>, Vec<usize>)>> {
    let Some(obj) = dict.get_item(key)? else {
        return Ok(None);
    };
    let np = dict.py().import("numpy")?;
    let converted = np
        .call_method1("ascontiguousarray", (obj, dtype))
        .map_err(|e| {
            DeemError::InvalidInput(format!("{field} must be an array of {dtype}: {e}"))
        })?;
    let arr = converted
        .cast::<PyArrayDyn<T>>()
        .map_err(|_| DeemError::InvalidInput(format!("{field} must be an array of {dtype}")))?;
    let shape = arr.shape().to_vec();
    let values = arr.readonly().as_slice()?.to_vec();
    Ok(Some((values, shape)))
}

/// A required array with rows of `cols` entries (`cols == 0`: one dimension), `rows`
/// of them when given.
pub(super) fn rows<T: numpy::Element + Copy>(
    dict: &Bound<'_, PyDict>,
    key: &str,
    dtype: &str,
    cols: usize,
    rows: Option<usize>,
) -> PyResult<Option<Vec<T>>> {
    let Some((values, shape)) = array::<T>(dict, key, dtype, key)? else {
        return Ok(None);
    };
    let ok = if cols == 0 {
        shape.len() == 1
    } else {
        shape.len() == 2 && shape[1] == cols
    } && rows.is_none_or(|n| shape[0] == n);
    if !ok {
        let want = match (cols, rows) {
            (0, Some(n)) => format!("[{n}]"),
            (0, None) => "[k]".to_string(),
            (c, Some(n)) => format!("[{n}, {c}]"),
            (c, None) => format!("[k, {c}]"),
        };
        return Err(DeemError::invalid(
            key,
            &format!("must have shape {want}"),
            format!("{shape:?}"),
        )
        .into());
    }
    Ok(Some(values))
}

fn required<T: numpy::Element + Copy>(
    dict: &Bound<'_, PyDict>,
    key: &str,
    dtype: &str,
    cols: usize,
    n: Option<usize>,
) -> PyResult<Vec<T>> {
    rows(dict, key, dtype, cols, n)?.ok_or_else(|| missing(key).into())
}

pub(super) fn vectors(flat: &[f64]) -> Vec<Vector> {
    flat.chunks_exact(2)
        .map(|c| Vector::new(c[0], c[1]))
        .collect()
}

fn scalar<'py, T: for<'a> FromPyObject<'a, 'py>>(
    dict: &Bound<'py, PyDict>,
    key: &str,
    what: &str,
) -> PyResult<Option<T>> {
    match dict.get_item(key)? {
        None => Ok(None),
        Some(v) => v
            .extract::<T>()
            .map(Some)
            .map_err(|_| DeemError::invalid(key, &format!("must be {what}"), v.to_string()).into()),
    }
}

fn excitation(dict: &Bound<'_, PyDict>) -> PyResult<Excitation> {
    let kind: String =
        scalar(dict, "kind", "a string")?.ok_or_else(|| missing("excitation.kind"))?;
    let Some(keys) = Excitation::keys(&kind) else {
        let known: Vec<String> = KINDS.iter().map(|(name, _)| format!("'{name}'")).collect();
        return Err(DeemError::invalid(
            "excitation.kind",
            &format!("must be one of {}", known.join(", ")),
            format!("{kind:?}"),
        )
        .into());
    };
    for key in dict.keys() {
        let key: String = key.extract()?;
        if key != "kind" && !keys.contains(&key.as_str()) {
            return Err(DeemError::InvalidInput(format!(
                "excitation.{key} is not a key of a {kind:?} excitation (keys: {})",
                keys.join(", ")
            ))
            .into());
        }
    }
    let num = |key: &str| -> PyResult<f64> {
        scalar::<f64>(dict, key, "a number")?
            .ok_or_else(|| missing(&format!("excitation.{key}")).into())
    };
    let direction = || -> PyResult<Vector> {
        let v = required::<f64>(dict, "direction", "float64", 0, Some(2)).map_err(|_| {
            DeemError::InvalidInput("excitation.direction must be 2 numbers".into())
        })?;
        Ok(Vector::new(v[0], v[1]))
    };
    Ok(match kind.as_str() {
        "growing_sine" => Excitation::GrowingSine {
            rate: num("rate")?,
            frequency: num("frequency")?,
            direction: direction()?,
        },
        "sine" => Excitation::Sine {
            amplitude: num("amplitude")?,
            frequency: num("frequency")?,
            direction: direction()?,
        },
        "half_sine" => Excitation::HalfSine {
            amplitude: num("amplitude")?,
            duration: num("duration")?,
            start: num("start")?,
            direction: direction()?,
        },
        "record" => {
            let time = required::<f64>(dict, "time", "float64", 0, None)?;
            let acc = required::<f64>(dict, "acceleration", "float64", 2, Some(time.len()))?;
            Excitation::Record {
                time,
                acceleration: vectors(&acc),
            }
        }
        "none" => Excitation::None,
        other => {
            return Err(DeemError::InvalidInput(format!(
                "excitation.kind {other:?} is in excitation::KINDS but not converted"
            ))
            .into())
        }
    })
}

/// The liquid of the flat dict's `fluid` entry (docs/core-interface.md): every key of
/// `FLUID_KEYS`, no other.
fn fluid(dict: &Bound<'_, PyDict>) -> PyResult<FluidSpec> {
    for key in dict.keys() {
        let key: String = key.extract()?;
        if !FLUID_KEYS.contains(&key.as_str()) {
            return Err(DeemError::InvalidInput(format!(
                "fluid.{key} is not a key of a fluid (keys: {})",
                FLUID_KEYS.join(", ")
            ))
            .into());
        }
    }
    let num = |key: &str| -> PyResult<f64> {
        scalar::<f64>(dict, key, "a number")?.ok_or_else(|| missing(&format!("fluid.{key}")).into())
    };
    let name = |key: &str, names: &[&str]| -> PyResult<usize> {
        let v: String =
            scalar(dict, key, "a string")?.ok_or_else(|| missing(&format!("fluid.{key}")))?;
        names.iter().position(|n| *n == v).ok_or_else(|| {
            let known: Vec<String> = names.iter().map(|n| format!("'{n}'")).collect();
            DeemError::invalid(
                &format!("fluid.{key}"),
                &format!("must be one of {}", known.join(", ")),
                format!("{v:?}"),
            )
            .into()
        })
    };
    let coefficient = num("added_mass_coefficient")?;
    Ok(FluidSpec {
        density: num("density")?,
        viscosity: num("viscosity")?,
        thickness: num("thickness")?,
        added_mass: match name("added_mass", &ADDED_MASS)? {
            0 => AddedMass::Potential,
            _ => AddedMass::Isotropic(coefficient),
        },
        linear_drag: num("linear_drag")?,
        form_drag: num("form_drag")?,
        rotational_drag: num("rotational_drag")?,
        motion: match name("motion", &MOTIONS)? {
            0 => FluidMotion::Still,
            _ => FluidMotion::WithBase,
        },
        // Optional: absent or None is no hindrance.
        hindered_cell: scalar::<Option<f64>>(dict, "hindered_cell", "a number or None")?.flatten(),
    })
}

/// The `method` of a name (`field` names it in the error).
pub fn contact_method(field: &str, name: &str) -> Result<ContactMethod, DeemError> {
    ContactMethod::from_name(name).ok_or_else(|| {
        DeemError::invalid(
            field,
            "must be 'chord' or 'perram-wertheim'",
            format!("{name:?}"),
        )
    })
}

/// The dashpot treatment of a name (`field` names it in the error).
pub fn dashpot(field: &str, name: &str) -> Result<Dashpot, DeemError> {
    Dashpot::from_name(name).ok_or_else(|| {
        let names: Vec<String> = Dashpot::ALL
            .iter()
            .map(|d| format!("'{}'", d.name()))
            .collect();
        DeemError::invalid(
            field,
            &format!("must be one of {}", names.join(", ")),
            format!("{name:?}"),
        )
    })
}

/// The keys of a running simulation's exact state (`Continuation`; Python's `continuation`):
/// all or none. Exported as `_core.CONTINUATION_KEYS`.
pub const CONTINUATION_KEYS: [&str; 9] = [
    "time_origin",
    "step_origin",
    "acceleration",
    "angular_acceleration",
    "history_tangential",
    "history_normal",
    "history_point",
    "history_chord",
    "history_sliding",
];

/// The energy accounting's keys of a continuation (`EnergyContinuation`; Python's
/// `ENERGY_CONTINUATION_KEYS`): both or neither, with a scene that accounts for energy.
/// Exported as `_core.ENERGY_CONTINUATION_KEYS`.
pub const ENERGY_CONTINUATION_KEYS: [&str; 2] = ["energy_totals", "history_energy"];

/// The energy accounting's state in a continuation of the flat dict, if its keys are
/// there (`k` history entries).
fn energy_continuation(flat: &Bound<'_, PyDict>, k: usize) -> PyResult<Option<EnergyContinuation>> {
    let totals = rows::<f64>(flat, "energy_totals", "float64", 0, Some(5))?;
    let contacts = rows::<f64>(flat, "history_energy", "float64", 3, Some(k))?;
    // Optional: given (by `state()`) only for a scene of the Hertz–Mindlin law.
    let hertz = rows::<f64>(flat, "history_energy_hertz", "float64", 2, Some(k))?;
    // Optional: given (by `state()`) only for a scene with rolling resistance.
    let rolling = rows::<f64>(flat, "history_energy_rolling", "float64", 2, Some(k))?;
    // Given (by `state()`) for a scene under a liquid, and only there.
    let liquid = rows::<f64>(flat, "energy_totals_liquid", "float64", 0, Some(2))?;
    let immersed = flat.get_item("fluid")?.is_some_and(|f| !f.is_none());
    let liquid = match (liquid, immersed, totals.is_some()) {
        (Some(l), true, true) => [l[0], l[1]],
        (None, false, _) | (None, true, false) => [0.0; 2],
        (Some(_), _, _) => {
            return Err(DeemError::InvalidInput(
                "energy_totals_liquid is given without a fluid and energy_totals: it is the \
                 energy accounting's under a liquid"
                    .into(),
            )
            .into())
        }
        (None, true, true) => {
            return Err(DeemError::InvalidInput(
                "the scene has a fluid and the continuation energy_totals but no \
                 energy_totals_liquid (the liquid's work and drag dissipation so far)"
                    .into(),
            )
            .into())
        }
    };
    match (totals, contacts) {
        (None, None) => Ok(None),
        (Some(t), Some(c)) => Ok(Some(EnergyContinuation {
            totals: EnergyTotals::from_array([t[0], t[1], t[2], t[3], t[4]]).with_liquid(liquid),
            contacts: c.chunks_exact(3).map(|r| [r[0], r[1], r[2]]).collect(),
            hertz: (hertz.unwrap_or_default().chunks_exact(2))
                .map(|r| [r[0], r[1]])
                .collect(),
            rolling: (rolling.unwrap_or_default().chunks_exact(2))
                .map(|r| [r[0], r[1]])
                .collect(),
        })),
        _ => Err(DeemError::InvalidInput(format!(
            "the keys {} come together",
            ENERGY_CONTINUATION_KEYS.join(", ")
        ))
        .into()),
    }
}

/// The continuation (`Continuation`) of the flat dict, if its keys are there (`n` particles,
/// `k` history entries).
fn continuation(flat: &Bound<'_, PyDict>, n: usize, k: usize) -> PyResult<Option<Continuation>> {
    let mut given = Vec::new();
    for key in CONTINUATION_KEYS {
        if flat.contains(key)? {
            given.push(key);
        }
    }
    if given.is_empty() {
        for key in ENERGY_CONTINUATION_KEYS {
            if flat.contains(key)? {
                return Err(DeemError::InvalidInput(format!(
                    "{key} is given without the continuation keys {}",
                    CONTINUATION_KEYS.join(", ")
                ))
                .into());
            }
        }
        return Ok(None);
    }
    if let Some(absent) = CONTINUATION_KEYS.iter().find(|key| !given.contains(key)) {
        return Err(DeemError::InvalidInput(format!(
            "{absent} is missing: the keys {} come together",
            CONTINUATION_KEYS.join(", ")
        ))
        .into());
    }
    let time: f64 =
        scalar(flat, "time_origin", "a number")?.ok_or_else(|| missing("time_origin"))?;
    let step: u64 = scalar(flat, "step_origin", "a non-negative integer")?
        .ok_or_else(|| missing("step_origin"))?;
    let acceleration = vectors(&required::<f64>(
        flat,
        "acceleration",
        "float64",
        2,
        Some(n),
    )?);
    let angular_acceleration =
        required::<f64>(flat, "angular_acceleration", "float64", 0, Some(n))?;
    let k = Some(k);
    let tangential = required::<f64>(flat, "history_tangential", "float64", 0, k)?;
    let normal = vectors(&required::<f64>(flat, "history_normal", "float64", 2, k)?);
    let point = vectors(&required::<f64>(flat, "history_point", "float64", 2, k)?);
    let chord = vectors(&required::<f64>(flat, "history_chord", "float64", 4, k)?);
    let sliding = required::<bool>(flat, "history_sliding", "bool", 0, k)?;
    // Optional: given (by `state()`) only for a scene with rolling resistance.
    let rolling = rows::<f64>(flat, "history_rolling", "float64", 0, k)?;
    // Optional: given (by `state()`) only for a scene with the implicit dashpot.
    let force = rows::<f64>(flat, "history_force", "float64", 2, k)?.map(|f| vectors(&f));
    let contacts = (0..tangential.len())
        .map(|q| ContactState {
            tangential: tangential[q],
            normal: normal[q],
            point: point[q],
            chord: [chord[2 * q], chord[2 * q + 1]],
            sliding: sliding[q],
            rolling: rolling.as_ref().map_or(0.0, |r| r[q]),
            force: force.as_ref().map_or(Vector::zeros(), |f| f[q]),
        })
        .collect();
    Ok(Some(Continuation {
        origin: (time, step),
        acceleration,
        angular_acceleration,
        contacts,
        energy: energy_continuation(flat, tangential.len())?,
        built_at: None,
    }))
}

/// The optional key of the continuation of a periodic scene (`Continuation::built_at`),
/// exported as `_core.PERIODIC_CONTINUATION_KEY`.
pub const BUILT_AT_KEY: &str = "periodic_built_at";

/// The flat dict's `periodic` box and `tilt` (each two numbers, optional), and a
/// periodic continuation's `periodic_built_at` put into `continuation`.
fn periodic_and_tilt(
    flat: &Bound<'_, PyDict>,
    n: usize,
    continuation: &mut Option<Continuation>,
) -> PyResult<(Option<Periodic>, Option<Tilt>)> {
    let periodic = rows::<f64>(flat, "periodic", "float64", 0, Some(2))?.map(|v| Periodic {
        x0: v[0],
        length: v[1],
    });
    let tilt = rows::<f64>(flat, "tilt", "float64", 0, Some(2))?.map(|v| Tilt {
        rate: v[0],
        start: v[1],
    });
    if let Some(at) = rows::<f64>(flat, BUILT_AT_KEY, "float64", 2, Some(n))? {
        match continuation {
            Some(r) => r.built_at = Some(vectors(&at)),
            None => {
                return Err(DeemError::InvalidInput(format!(
                    "{BUILT_AT_KEY} must come with the continuation keys ({})",
                    CONTINUATION_KEYS.join(", ")
                ))
                .into())
            }
        }
    }
    Ok((periodic, tilt))
}

/// A `SceneSpec` from the flat scene dict (not yet validated: `World::new` does that).
pub fn scene_from_flat(flat: &Bound<'_, PyDict>) -> PyResult<SceneSpec> {
    let shape = required::<u8>(flat, "shape", "uint8", 0, None)?;
    let n = Some(shape.len());
    let position = vectors(&required::<f64>(flat, "position", "float64", 2, n)?);
    let semi_axes = required::<f64>(flat, "semi_axes", "float64", 2, n)?;
    let angle = required::<f64>(flat, "angle", "float64", 0, n)?;
    let velocity = vectors(&required::<f64>(flat, "velocity", "float64", 2, n)?);
    let omega = required::<f64>(flat, "omega", "float64", 0, n)?;
    let bonded = required::<bool>(flat, "bonded", "bool", 0, n)?;
    let material = required::<u32>(flat, "material", "uint32", 0, n)?;
    let mut particles = Vec::with_capacity(shape.len());
    for k in 0..shape.len() {
        let kind = match shape[k] {
            0 => ShapeKind::Disk,
            1 => ShapeKind::Ellipse,
            s => {
                return Err(DeemError::invalid(
                    &format!("particles[{k}].shape"),
                    "must be 0 (disk) or 1 (ellipse)",
                    s,
                )
                .into())
            }
        };
        particles.push(ParticleSpec {
            shape: kind,
            position: position[k],
            semi_axes: [semi_axes[2 * k], semi_axes[2 * k + 1]],
            angle: angle[k],
            velocity: velocity[k],
            omega: omega[k],
            bonded: bonded[k],
            material: material[k],
        });
    }
    let wall_point = vectors(&required::<f64>(flat, "wall_point", "float64", 2, None)?);
    let w = Some(wall_point.len());
    let wall_normal = vectors(&required::<f64>(flat, "wall_normal", "float64", 2, w)?);
    let wall_material = required::<u32>(flat, "wall_material", "uint32", 0, w)?;
    let walls = (0..wall_point.len())
        .map(|k| WallSpec {
            point: wall_point[k],
            normal: wall_normal[k],
            material: wall_material[k],
        })
        .collect();
    let mut materials: Vec<Material> = required::<f64>(flat, "materials", "float64", 6, None)?
        .chunks_exact(6)
        .map(|r| Material::from_row([r[0], r[1], r[2], r[3], r[4], r[5]]))
        .collect();
    // Optional: the rolling resistance of each material (absent: none).
    let rolling = rows::<f64>(
        flat,
        "material_rolling",
        "float64",
        2,
        Some(materials.len()),
    )?;
    for (m, r) in materials
        .iter_mut()
        .zip(rolling.unwrap_or_default().chunks_exact(2))
    {
        (m.rolling_friction, m.rolling_damping) = (r[0], r[1]);
    }
    // Optional: the Hertz–Mindlin law's moduli (absent: the linear law).
    let hertz = rows::<f64>(flat, "material_hertz", "float64", 3, Some(materials.len()))?;
    for (m, r) in materials
        .iter_mut()
        .zip(hertz.unwrap_or_default().chunks_exact(3))
    {
        (m.youngs_modulus, m.poisson_ratio, m.restitution) = (r[0], r[1], r[2]);
    }
    let gravity = required::<f64>(flat, "gravity", "float64", 0, Some(2))?;
    let dt: f64 = scalar(flat, "dt", "a number")?.ok_or_else(|| missing("dt"))?;
    let exc = flat
        .get_item("excitation")?
        .ok_or_else(|| missing("excitation"))?;
    let exc = exc
        .cast::<PyDict>()
        .map_err(|_| DeemError::InvalidInput("excitation must be a dict".into()))?;
    let hi = rows::<u32>(flat, "history_i", "uint32", 0, None)?.unwrap_or_default();
    let k = Some(hi.len());
    let hj = rows::<u32>(flat, "history_j", "uint32", 0, k)?.unwrap_or_default();
    let hs = rows::<f64>(flat, "history_spring", "float64", 2, k)?.unwrap_or_default();
    if hj.len() != hi.len() || hs.len() != 2 * hi.len() {
        return Err(DeemError::InvalidInput(
            "history_i, history_j and history_spring must be given together".into(),
        )
        .into());
    }
    let history = (0..hi.len())
        .map(|k| HistorySpec {
            i: hi[k],
            j: hj[k],
            spring_force: Vector::new(hs[2 * k], hs[2 * k + 1]),
        })
        .collect();
    let mut continuation = continuation(flat, shape.len(), hi.len())?;
    let (periodic, tilt) = periodic_and_tilt(flat, shape.len(), &mut continuation)?;
    let method: Option<String> = scalar(flat, "contact_method", "a string")?;
    let contact_method = match method {
        Some(name) => contact_method("contact_method", &name)?,
        None => ContactMethod::Chord,
    };
    let dashpot_name: Option<String> = scalar(flat, "dashpot", "a string")?;
    let dashpot = match dashpot_name {
        Some(name) => dashpot("dashpot", &name)?,
        None => Dashpot::Predicted,
    };
    let wall_drives = super::walls::drives_from_flat(flat, wall_point.len())?;
    let fluid = match flat.get_item("fluid")? {
        None => None,
        Some(f) if f.is_none() => None,
        Some(f) => {
            Some(fluid(f.cast::<PyDict>().map_err(|_| {
                DeemError::InvalidInput("fluid must be a dict".into())
            })?)?)
        }
    };
    Ok(SceneSpec {
        particles,
        walls,
        materials,
        gravity: Vector::new(gravity[0], gravity[1]),
        dt,
        excitation: excitation(exc)?,
        history,
        reference_position: rows::<f64>(flat, "reference_position", "float64", 2, n)?
            .map(|v| vectors(&v)),
        reference_angle: rows::<f64>(flat, "reference_angle", "float64", 0, n)?,
        time: scalar(flat, "time", "a number")?.unwrap_or(0.0),
        step: scalar(flat, "step", "a non-negative integer")?.unwrap_or(0),
        continuation,
        contact_method,
        energy: scalar(flat, "energy", "a bool")?.unwrap_or(false),
        wall_drives,
        periodic,
        tilt,
        fluid,
        dashpot,
    })
}

pub(super) fn pairs(v: impl Iterator<Item = Vector>) -> Array2<f64> {
    let flat: Vec<f64> = v.flat_map(|x| [x.x, x.y]).collect();
    let n = flat.len() / 2;
    Array2::from_shape_vec((n, 2), flat).expect("two columns")
}

/// The flat scene dict of `spec` (every key, the optional ones included).
pub fn scene_to_flat<'py>(py: Python<'py>, spec: &SceneSpec) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let p = &spec.particles;
    let shape: Vec<u8> = p
        .iter()
        .map(|q| match q.shape {
            ShapeKind::Disk => 0,
            ShapeKind::Ellipse => 1,
        })
        .collect();
    d.set_item("shape", shape.into_pyarray(py))?;
    d.set_item(
        "position",
        pairs(p.iter().map(|q| q.position)).into_pyarray(py),
    )?;
    let axes = pairs(
        p.iter()
            .map(|q| Vector::new(q.semi_axes[0], q.semi_axes[1])),
    );
    d.set_item("semi_axes", axes.into_pyarray(py))?;
    let angle: Vec<f64> = p.iter().map(|q| q.angle).collect();
    d.set_item("angle", angle.into_pyarray(py))?;
    d.set_item(
        "velocity",
        pairs(p.iter().map(|q| q.velocity)).into_pyarray(py),
    )?;
    let omega: Vec<f64> = p.iter().map(|q| q.omega).collect();
    d.set_item("omega", omega.into_pyarray(py))?;
    let bonded: Vec<bool> = p.iter().map(|q| q.bonded).collect();
    d.set_item("bonded", bonded.into_pyarray(py))?;
    let material: Vec<u32> = p.iter().map(|q| q.material).collect();
    d.set_item("material", material.into_pyarray(py))?;
    let w = &spec.walls;
    d.set_item(
        "wall_point",
        pairs(w.iter().map(|q| q.point)).into_pyarray(py),
    )?;
    d.set_item(
        "wall_normal",
        pairs(w.iter().map(|q| q.normal)).into_pyarray(py),
    )?;
    let wm: Vec<u32> = w.iter().map(|q| q.material).collect();
    d.set_item("wall_material", wm.into_pyarray(py))?;
    let mats: Vec<f64> = spec
        .materials
        .iter()
        .flat_map(|m| {
            [
                m.density,
                m.normal_stiffness,
                m.tangential_stiffness,
                m.normal_damping,
                m.tangential_damping,
                m.friction,
            ]
        })
        .collect();
    let rows = mats.len() / 6;
    d.set_item(
        "materials",
        Array2::from_shape_vec((rows, 6), mats)
            .expect("six columns")
            .into_pyarray(py),
    )?;
    let rolling = spec
        .materials
        .iter()
        .map(|m| Vector::new(m.rolling_friction, m.rolling_damping));
    if rolling.clone().any(|r| r != Vector::zeros()) {
        d.set_item("material_rolling", pairs(rolling).into_pyarray(py))?;
    }
    if spec.materials.iter().any(Material::is_hertz) {
        let hertz: Vec<f64> = (spec.materials.iter())
            .flat_map(|m| [m.youngs_modulus, m.poisson_ratio, m.restitution])
            .collect();
        let hertz = Array2::from_shape_vec((rows, 3), hertz).expect("three columns");
        d.set_item("material_hertz", hertz.into_pyarray(py))?;
    }
    d.set_item(
        "gravity",
        vec![spec.gravity.x, spec.gravity.y].into_pyarray(py),
    )?;
    d.set_item("dt", spec.dt)?;
    let e = PyDict::new(py);
    let dir = |v: &Vector| vec![v.x, v.y];
    e.set_item("kind", spec.excitation.kind())?;
    match &spec.excitation {
        Excitation::None => {}
        Excitation::GrowingSine {
            rate,
            frequency,
            direction,
        } => {
            e.set_item("rate", rate)?;
            e.set_item("frequency", frequency)?;
            e.set_item("direction", dir(direction).into_pyarray(py))?;
        }
        Excitation::Sine {
            amplitude,
            frequency,
            direction,
        } => {
            e.set_item("amplitude", amplitude)?;
            e.set_item("frequency", frequency)?;
            e.set_item("direction", dir(direction).into_pyarray(py))?;
        }
        Excitation::HalfSine {
            amplitude,
            duration,
            start,
            direction,
        } => {
            e.set_item("amplitude", amplitude)?;
            e.set_item("duration", duration)?;
            e.set_item("start", start)?;
            e.set_item("direction", dir(direction).into_pyarray(py))?;
        }
        Excitation::Record { time, acceleration } => {
            e.set_item("time", time.clone().into_pyarray(py))?;
            e.set_item(
                "acceleration",
                pairs(acceleration.iter().copied()).into_pyarray(py),
            )?;
        }
    }
    d.set_item("excitation", e)?;
    let h = &spec.history;
    let hi: Vec<u32> = h.iter().map(|x| x.i).collect();
    let hj: Vec<u32> = h.iter().map(|x| x.j).collect();
    d.set_item("history_i", hi.into_pyarray(py))?;
    d.set_item("history_j", hj.into_pyarray(py))?;
    d.set_item(
        "history_spring",
        pairs(h.iter().map(|x| x.spring_force)).into_pyarray(py),
    )?;
    let positions: Vec<Vector> = match &spec.reference_position {
        Some(r) => r.clone(),
        None => p.iter().map(|q| q.position).collect(),
    };
    d.set_item(
        "reference_position",
        pairs(positions.into_iter()).into_pyarray(py),
    )?;
    let angles: Vec<f64> = match &spec.reference_angle {
        Some(r) => r.clone(),
        None => p.iter().map(|q| q.angle).collect(),
    };
    d.set_item("reference_angle", angles.into_pyarray(py))?;
    d.set_item("time", spec.time)?;
    d.set_item("step", spec.step)?;
    d.set_item("contact_method", spec.contact_method.name())?;
    if spec.energy {
        d.set_item("energy", true)?;
    }
    if spec.dashpot != Dashpot::Predicted {
        d.set_item("dashpot", spec.dashpot.name())?;
    }
    super::walls::drives_to_flat(&d, &spec.wall_drives)?;
    if let Some(f) = &spec.fluid {
        let e = PyDict::new(py);
        let (kind, coefficient) = match f.added_mass {
            AddedMass::Potential => (ADDED_MASS[0], 0.0),
            AddedMass::Isotropic(c) => (ADDED_MASS[1], c),
        };
        let motion = match f.motion {
            FluidMotion::Still => MOTIONS[0],
            FluidMotion::WithBase => MOTIONS[1],
        };
        let values = [
            f.density,
            f.viscosity,
            f.thickness,
            f.linear_drag,
            f.form_drag,
            f.rotational_drag,
        ];
        let numeric = [
            "density",
            "viscosity",
            "thickness",
            "linear_drag",
            "form_drag",
            "rotational_drag",
        ];
        for (key, v) in numeric.into_iter().zip(values) {
            e.set_item(key, v)?;
        }
        e.set_item("added_mass", kind)?;
        e.set_item("added_mass_coefficient", coefficient)?;
        e.set_item("motion", motion)?;
        if let Some(cell) = f.hindered_cell {
            e.set_item("hindered_cell", cell)?;
        }
        d.set_item("fluid", e)?;
    }
    if let Some(r) = &spec.continuation {
        d.set_item("time_origin", r.origin.0)?;
        d.set_item("step_origin", r.origin.1)?;
        d.set_item(
            "acceleration",
            pairs(r.acceleration.iter().copied()).into_pyarray(py),
        )?;
        d.set_item(
            "angular_acceleration",
            r.angular_acceleration.clone().into_pyarray(py),
        )?;
        let c = &r.contacts;
        let tangential: Vec<f64> = c.iter().map(|x| x.tangential).collect();
        d.set_item("history_tangential", tangential.into_pyarray(py))?;
        d.set_item(
            "history_normal",
            pairs(c.iter().map(|x| x.normal)).into_pyarray(py),
        )?;
        d.set_item(
            "history_point",
            pairs(c.iter().map(|x| x.point)).into_pyarray(py),
        )?;
        let chord: Vec<f64> = c
            .iter()
            .flat_map(|x| [x.chord[0].x, x.chord[0].y, x.chord[1].x, x.chord[1].y])
            .collect();
        let chord = Array2::from_shape_vec((c.len(), 4), chord).expect("four columns");
        d.set_item("history_chord", chord.into_pyarray(py))?;
        let sliding: Vec<bool> = c.iter().map(|x| x.sliding).collect();
        d.set_item("history_sliding", sliding.into_pyarray(py))?;
        if spec.materials.iter().any(|m| m.rolling_friction > 0.0) {
            let rolling: Vec<f64> = c.iter().map(|x| x.rolling).collect();
            d.set_item("history_rolling", rolling.into_pyarray(py))?;
        }
        if spec.dashpot != Dashpot::Predicted {
            d.set_item(
                "history_force",
                pairs(c.iter().map(|x| x.force)).into_pyarray(py),
            )?;
        }
        if let Some(e) = &r.energy {
            d.set_item(
                "energy_totals",
                e.totals.to_array().to_vec().into_pyarray(py),
            )?;
            if spec.fluid.is_some() {
                let liquid = e.totals.liquid().to_vec();
                d.set_item("energy_totals_liquid", liquid.into_pyarray(py))?;
            }
            let rows: Vec<f64> = e.contacts.iter().flatten().copied().collect();
            let rows = Array2::from_shape_vec((e.contacts.len(), 3), rows).expect("three columns");
            d.set_item("history_energy", rows.into_pyarray(py))?;
            if !e.hertz.is_empty() {
                let rows: Vec<f64> = e.hertz.iter().flatten().copied().collect();
                let rows = Array2::from_shape_vec((e.hertz.len(), 2), rows).expect("two columns");
                d.set_item("history_energy_hertz", rows.into_pyarray(py))?;
            }
            if !e.rolling.is_empty() {
                let rows: Vec<f64> = e.rolling.iter().flatten().copied().collect();
                let rows = Array2::from_shape_vec((e.rolling.len(), 2), rows).expect("two columns");
                d.set_item("history_energy_rolling", rows.into_pyarray(py))?;
            }
        }
        if let Some(at) = &r.built_at {
            d.set_item(BUILT_AT_KEY, pairs(at.iter().copied()).into_pyarray(py))?;
        }
    }
    if let Some(b) = &spec.periodic {
        d.set_item("periodic", vec![b.x0, b.length].into_pyarray(py))?;
    }
    if let Some(t) = &spec.tilt {
        d.set_item("tilt", vec![t.rate, t.start].into_pyarray(py))?;
    }
    Ok(d)
}
