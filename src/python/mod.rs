//! The Python package's native module, `dragline._core` (feature `python`, built by maturin:
//! `pip install .`). A thin adapter like the node and the command line: rigs in, the same
//! settle answers and chart tables out as `dragline settle --json` and `dragline chart`, with
//! the same refusal texts. The Python side (`src/python/dragline/`) turns these into typed
//! results, NumPy columns and Dask studies. The GIL is released while the engine runs.

use crate::answer;
use crate::chart::table::{columns, Cells};
use crate::chart::{run as run_chart, ChartError, ChartSpec, Lengths, Shard};
use crate::ranges::{OutOfRange, MAX_WALL};
use crate::rig::{
    load_rig_file, parse_rig, reference_rig, ArtificialPreset, Payload, RigSpec, REFERENCE_RIG_YAML,
};
use crate::settle::{find_preset, Command, CommandError, Method};
use nalgebra::Vector3;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

create_exception!(
    _core,
    InputError,
    PyValueError,
    "A value the rig or the engine refuses: `field`, `value` and `limit` ([low, high], in \
     `unit`) name it, and the message says what to give instead."
);
create_exception!(
    _core,
    RigError,
    PyValueError,
    "A rig file or rig mapping that cannot be read or is not a valid rig: the message names the \
     source, the field and the problem."
);

/// A rig: its spec, and the YAML text it was read from (so it can be pickled and sent to Dask
/// workers).
#[pyclass(frozen, name = "Rig", module = "dragline._core")]
pub struct PyRig {
    spec: RigSpec,
    text: String,
    source: String,
}

fn rig_error(source: &str, e: &crate::rig::RigError) -> PyErr {
    RigError::new_err(format!("{source}: {}", e.problem()))
}

#[pymethods]
impl PyRig {
    /// The embedded 1/16-scale reference rig.
    #[staticmethod]
    fn reference() -> PyRig {
        PyRig {
            spec: reference_rig(),
            text: REFERENCE_RIG_YAML.to_string(),
            source: "embedded reference rig".into(),
        }
    }

    /// A rig file (`dragline-rig/1` YAML, SI units).
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<PyRig> {
        let source = path.display().to_string();
        let spec = load_rig_file(&path).map_err(|e| rig_error(&source, &e))?;
        let text = std::fs::read_to_string(&path)
            .map_err(|e| RigError::new_err(format!("{source}: cannot read: {e}")))?;
        Ok(PyRig { spec, text, source })
    }

    /// Rig text (`dragline-rig/1` YAML, or JSON, which is YAML too); `source` names it in errors.
    #[staticmethod]
    #[pyo3(signature = (text, source = "rig text".to_string()))]
    fn from_yaml(text: String, source: String) -> PyResult<PyRig> {
        let spec = parse_rig(&text).map_err(|e| rig_error(&source, &e))?;
        Ok(PyRig { spec, text, source })
    }

    /// The rig's name.
    #[getter]
    fn name(&self) -> &str {
        &self.spec.name
    }

    /// Where the rig came from (a path, `embedded reference rig`, or what `from_yaml` was told).
    #[getter]
    fn source(&self) -> &str {
        &self.source
    }

    /// The YAML text the rig was read from.
    #[getter]
    fn text(&self) -> &str {
        &self.text
    }

    /// Segment (rope and chain) names, in the order of every result's tensions.
    #[getter]
    fn segment_names(&self) -> Vec<String> {
        self.spec.ropes.iter().map(|r| r.name.clone()).collect()
    }

    /// Artificial-load preset names; the first is the default.
    #[getter]
    fn presets(&self) -> Vec<String> {
        let mut names: Vec<String> = self.spec.presets.iter().map(|p| p.name.clone()).collect();
        names.swap(0, self.spec.default_preset);
        names
    }

    /// Commanded ranges: `hoist_length_m`, `drag_length_m`, `boom_azimuth_rad` ([low, high])
    /// and `max_payload_kg`.
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let l = &self.spec.limits;
        let d = PyDict::new(py);
        d.set_item("hoist_length_m", l.hoist_length_m)?;
        d.set_item("drag_length_m", l.drag_length_m)?;
        d.set_item("boom_azimuth_rad", l.boom_azimuth_rad)?;
        d.set_item("max_payload_kg", l.max_payload_kg)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!("Rig('{}' from {})", self.spec.name, self.source)
    }

    /// Pickled as its text and source (read again on the other side).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (String, String))> {
        let me = slf.get();
        let rebuild = slf.getattr("from_yaml")?;
        Ok((rebuild, (me.text.clone(), me.source.clone())))
    }
}

/// `err` with the refused value's `field`, `value`, `limit` and `unit` attached.
fn with_fields(
    py: Python<'_>,
    err: PyErr,
    field: &str,
    value: f64,
    limit: [f64; 2],
    unit: &str,
) -> PyErr {
    let v = err.value(py);
    let set = || -> PyResult<()> {
        v.setattr("field", field)?;
        v.setattr("value", value)?;
        v.setattr("limit", limit)?;
        v.setattr("unit", unit)
    };
    match set() {
        Ok(()) => err,
        Err(other) => other,
    }
}

/// A refused command value as an `InputError`, worded as the command line words it.
fn input_error(py: Python<'_>, e: &CommandError, name: &str) -> PyErr {
    let typed = e.value.to_string();
    let err = InputError::new_err(e.worded(name, Some(&typed)));
    with_fields(py, err, name, e.value, e.range, e.unit)
}

/// A plain value out of its range, as an `InputError`.
fn range_error(py: Python<'_>, name: &str, e: OutOfRange) -> PyErr {
    let r = e.range;
    let err = InputError::new_err(format!("{name} {e}"));
    with_fields(py, err, name, e.value, [r.lo, r.hi], r.unit)
}

/// The Python name of a command field.
fn arg_name(field: &str) -> &'static str {
    match field {
        "hoist_length" => "hoist",
        "drag_length" => "drag",
        "boom_azimuth" => "azimuth",
        "payload_mass" => "payload mass",
        _ => "payload cg",
    }
}

/// The options both engines take, checked: the preset and the method by name, the wall budget.
fn engine_options(
    py: Python<'_>,
    rig: &RigSpec,
    method_name: &str,
    preset: Option<&str>,
    max_wall: f64,
) -> PyResult<(ArtificialPreset, Method)> {
    let preset = find_preset(rig, preset).map_err(|e| InputError::new_err(e.to_string()))?;
    let method = method_name
        .parse::<Method>()
        .map_err(|e| InputError::new_err(format!("method {e}")))?;
    MAX_WALL
        .check(max_wall)
        .map_err(|e| range_error(py, "max_wall", e))?;
    Ok((preset, method))
}

fn payload(rig: &RigSpec, mass: Option<f64>, cg: Option<[f64; 3]>) -> Option<Payload> {
    mass.map(|mass_kg| Payload {
        mass_kg,
        cg_m: cg.map_or(rig.payload.cg_m, |c| Vector3::new(c[0], c[1], c[2])),
    })
}

/// One command settled from a slack start, as `dragline settle --json` does: returns that
/// document's JSON text (`status`, `message`, `equilibrium`).
#[pyfunction]
#[pyo3(signature = (rig, hoist, drag, azimuth = 0.0, payload_mass = None, payload_cg = None, method_name = "static", preset = None, max_wall = 120.0))]
#[allow(clippy::too_many_arguments)]
fn settle(
    py: Python<'_>,
    rig: &PyRig,
    hoist: f64,
    drag: f64,
    azimuth: f64,
    payload_mass: Option<f64>,
    payload_cg: Option<[f64; 3]>,
    method_name: &str,
    preset: Option<&str>,
    max_wall: f64,
) -> PyResult<String> {
    let spec = rig.spec.clone();
    let (preset, m) = engine_options(py, &spec, method_name, preset, max_wall)?;
    let cmd = Command {
        hoist_length_m: hoist,
        drag_length_m: drag,
        boom_azimuth_rad: azimuth,
        payload: payload(&spec, payload_mass, payload_cg),
    };
    cmd.validate(&spec.limits)
        .map_err(|e| input_error(py, &e, arg_name(e.field)))?;
    let name = spec.name.clone();
    let eq = py
        .detach(|| answer::settle(spec, preset, &cmd, m, max_wall, &|_| {}))
        .map_err(|e| InputError::new_err(e.to_string()))?;
    let verdict = answer::verdict(&eq);
    let message = match &verdict {
        answer::Verdict::Converged => None,
        answer::Verdict::Unreachable(m)
        | answer::Verdict::OverRating(m)
        | answer::Verdict::NotConverged(m) => Some(m.clone()),
    };
    let doc = serde_json::json!({
        "schema": "dragline-settle/1",
        "rig": rig.source,
        "rig_name": name,
        "status": verdict.status(),
        "message": message,
        "equilibrium": eq,
    });
    serde_json::to_string(&doc).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// The chart over `hoist` × `drag` (m), as `dragline chart` computes it: a list of
/// `(column name, values)` in the CSV's column order. Runs on `threads` threads (default 1).
#[pyfunction]
#[pyo3(signature = (rig, hoist, drag, azimuth = 0.0, payload_mass = None, payload_cg = None, method_name = "static", preset = None, max_wall = 120.0, threads = 1))]
#[allow(clippy::too_many_arguments)]
fn chart<'py>(
    py: Python<'py>,
    rig: &PyRig,
    hoist: Vec<f64>,
    drag: Vec<f64>,
    azimuth: f64,
    payload_mass: Option<f64>,
    payload_cg: Option<[f64; 3]>,
    method_name: &str,
    preset: Option<&str>,
    max_wall: f64,
    threads: usize,
) -> PyResult<Vec<(String, Bound<'py, PyAny>)>> {
    let spec = &rig.spec;
    let (preset, m) = engine_options(py, spec, method_name, preset, max_wall)?;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if threads == 0 || threads > cores {
        return Err(InputError::new_err(format!(
            "threads {threads}: give 1 to {cores} (this machine's cores)"
        )));
    }
    let chart_spec = ChartSpec {
        hoist_m: lengths("hoist", hoist)?,
        drag_m: lengths("drag", drag)?,
        azimuth_rad: azimuth,
        payload: payload(spec, payload_mass, payload_cg),
        method: m,
        rest_hold_s: None,
        max_wall_s: max_wall,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| PyValueError::new_err(format!("cannot start {threads} threads: {e}")))?;
    let result = py.detach(|| pool.install(|| run_chart(spec, &preset, &chart_spec, &|_| {})));
    let c = result.map_err(|e| match &e {
        ChartError::Command { error, .. } => input_error(py, error, arg_name(error.field)),
        _ => InputError::new_err(e.to_string()),
    })?;
    columns(&c)
        .into_iter()
        .map(|col| {
            let v = match col.cells {
                Cells::Number(v) => v.into_pyobject(py)?.into_any(),
                Cells::Flag(v) => v.into_pyobject(py)?.into_any(),
                Cells::Text(v) => v.into_pyobject(py)?.into_any(),
            };
            Ok((col.name, v))
        })
        .collect()
}

/// A list of chart lengths as `dragline chart` takes them (checked, to the nanometre).
fn lengths(name: &str, v: Vec<f64>) -> PyResult<Vec<f64>> {
    Lengths::List { lengths_m: v }
        .expand()
        .map_err(|e| InputError::new_err(format!("{name}: {e}")))
}

/// The cycles `[start, end)` of `total` that shard `index` of `count` (1-based) runs, the split
/// `dragline chart --shard K/N` uses.
#[pyfunction]
fn shard_cycles(total: usize, index: usize, count: usize) -> PyResult<(usize, usize)> {
    let r = Shard::new(index, count)
        .and_then(|s| s.cycles(total))
        .map_err(|e| InputError::new_err(format!("shard {index}/{count}: {e}")))?;
    Ok((r.start, r.end))
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyRig>()?;
    m.add_function(wrap_pyfunction!(settle, m)?)?;
    m.add_function(wrap_pyfunction!(chart, m)?)?;
    m.add_function(wrap_pyfunction!(shard_cycles, m)?)?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("RigError", m.py().get_type::<RigError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
