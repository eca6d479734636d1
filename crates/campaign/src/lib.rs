//! `rtoc_campaign._native`: the campaigns' loop in Rust
//! ([`cosim::campaign`]), called by `rtoc_campaign`'s Dask tasks one batch
//! at a time, and `T_bound` (the one implementation both engines use).
//!
//! ```python
//! from rtoc_campaign import native
//! loop = native.module().Loop("target/fmu")       # both FMUs, loaded once
//! cols = loop.run_batch([(ctrl_params, plant_params), ...], 1e-3, 12.0, 0.5)
//! cols["T"]                                        # one value per run
//! ```
//!
//! A batch runs with the interpreter's lock released: the threads of one
//! process run batches side by side (instances share nothing).

use cosim::campaign::{self, Friction, Reuse, Row, Run, Settings};
use cosim::{Fmus, Value};
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};

/// The two FMUs of a directory, loaded once.
#[pyclass(frozen)]
struct Loop {
    fmus: Fmus,
}

/// A parameter value from Python: bool, int, float or str (an
/// enumeration's item name, or a String).
fn value(name: &str, v: &Bound<'_, PyAny>) -> PyResult<Value> {
    if v.is_instance_of::<PyBool>() {
        Ok(Value::Boolean(v.extract()?))
    } else if v.is_instance_of::<PyInt>() {
        Ok(Value::Integer(v.extract()?))
    } else if v.is_instance_of::<PyFloat>() {
        Ok(Value::Real(v.extract()?))
    } else if v.is_instance_of::<PyString>() {
        Ok(Value::Text(v.extract()?))
    } else {
        Err(PyTypeError::new_err(format!(
            "{name} = {v}: a parameter value is a bool, an int, a float or a str"
        )))
    }
}

fn params(list: &Bound<'_, PyAny>) -> PyResult<Vec<(String, Value)>> {
    let mut out = Vec::new();
    for item in list.try_iter()? {
        let (name, v): (String, Bound<'_, PyAny>) = item?.extract()?;
        let v = value(&name, &v)?;
        out.push((name, v));
    }
    Ok(out)
}

fn reuse(name: &str) -> PyResult<Reuse> {
    match name {
        "fresh" => Ok(Reuse::Fresh),
        "reset" => Ok(Reuse::Reset),
        "saved_state" => Ok(Reuse::SavedState),
        _ => Err(PyValueError::new_err(format!(
            "reuse = {name:?}: one of \"fresh\", \"reset\", \"saved_state\""
        ))),
    }
}

/// The rows as columns (lists, one value per run).
fn columns<'py>(py: Python<'py>, rows: &[Row]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let col = |f: fn(&Row) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    d.set_item("nu", col(|r| r.nu))?;
    d.set_item("nu_hat", col(|r| r.nu_hat))?;
    d.set_item("T", col(|r| r.t))?;
    d.set_item("overshoot", col(|r| r.overshoot))?;
    let changes: Vec<i64> = rows.iter().map(|r| r.sign_changes).collect();
    d.set_item("sign_changes", changes)?;
    let settled: Vec<bool> = rows.iter().map(|r| r.settled).collect();
    d.set_item("settled", settled)?;
    d.set_item("end_time", col(|r| r.end_time))?;
    let errors: Vec<&str> = rows.iter().map(|r| r.error.as_str()).collect();
    d.set_item("error", errors)?;
    d.set_item("wall_time", col(|r| r.wall_time))?;
    Ok(d)
}

#[pymethods]
impl Loop {
    /// Loads `TimeOptimalController.fmu` and `RandomFrictionPlant.fmu`
    /// from `fmu_dir`.
    #[new]
    fn new(fmu_dir: &str) -> PyResult<Self> {
        let fmus = Fmus::load(fmu_dir).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        Ok(Self { fmus })
    }

    /// The rows of `runs`, each `(controller, plant)`: lists of `(name,
    /// value)` pairs, set in that order. A dict of columns: `nu`,
    /// `nu_hat`, `T`, `overshoot`, `sign_changes`, `settled`, `end_time`,
    /// `error`, `wall_time`. `reuse`: `saved_state` (the default),
    /// `reset` or `fresh` (see `cosim::campaign::Reuse`).
    #[pyo3(signature = (runs, step, stop_time, hold, reuse = "saved_state"))]
    fn run_batch<'py>(
        &self,
        py: Python<'py>,
        runs: &Bound<'py, PyAny>,
        step: f64,
        stop_time: f64,
        hold: f64,
        reuse: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let reuse = self::reuse(reuse)?;
        let mut batch = Vec::new();
        for run in runs.try_iter()? {
            let (c, p): (Bound<'py, PyAny>, Bound<'py, PyAny>) = run?.extract()?;
            batch.push(Run {
                controller: params(&c)?,
                plant: params(&p)?,
            });
        }
        let settings = Settings {
            step,
            stop_time,
            hold,
        };
        let fmus = &self.fmus;
        let rows = py.detach(|| campaign::run_batch(fmus, &settings, &batch, reuse));
        columns(py, &rows)
    }
}

/// `T_bound` (s) of a rest-to-rest move over `distance` (m) of the plant
/// behind its `dead_time` and actuator `lag` (s) at its constant level `nu`
/// (NaN where there is none): `cosim::campaign::t_bound`.
#[pyfunction]
#[pyo3(signature = (distance, mass, force_max, nu, friction_model, coulomb_ratio,
                    stribeck_velocity, stribeck_exponent, viscous_k, stiction, lag, dead_time))]
#[allow(clippy::too_many_arguments)]
fn t_bound(
    distance: f64,
    mass: f64,
    force_max: f64,
    nu: f64,
    friction_model: &str,
    coulomb_ratio: f64,
    stribeck_velocity: f64,
    stribeck_exponent: f64,
    viscous_k: f64,
    stiction: f64,
    lag: f64,
    dead_time: f64,
) -> f64 {
    let friction = Friction {
        model: friction_model,
        coulomb_ratio,
        stribeck_velocity,
        stribeck_exponent,
        viscous_k,
    };
    campaign::t_bound(
        distance, mass, force_max, nu, &friction, stiction, lag, dead_time,
    )
}

/// The module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Loop>()?;
    m.add_function(wrap_pyfunction!(t_bound, m)?)?;
    Ok(())
}
