//! Vehicles: read from a vehicle file, its text or a dictionary of its
//! fields, checked as the command line checks them.

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use tipover::file::VehicleFile;

create_exception!(
    tipover,
    VehicleError,
    PyValueError,
    "A vehicle file or dictionary that is not a valid vehicle; the message names the field."
);

/// Deepest nesting of a vehicle dictionary.
const MAX_DICT_DEPTH: usize = 8;
/// Most entries of a vehicle dictionary.
const MAX_DICT_ENTRIES: usize = 10_000;

/// A checked vehicle, as read from a vehicle file (TOML; see vehicles/README.md).
#[pyclass(frozen, module = "tipover")]
#[derive(Debug)]
pub struct Vehicle {
    pub(crate) file: VehicleFile,
    /// The vehicle file's text, for pickling (to Dask workers).
    text: String,
}

impl Vehicle {
    /// The vehicle file's text (its `[dynamics]` table is read from it).
    pub(crate) fn text(&self) -> &str {
        &self.text
    }

    fn parse(origin: &str, text: &str) -> PyResult<Self> {
        tipover_app::vehicle::parse(origin, text)
            .map(|file| Self {
                file,
                text: text.to_string(),
            })
            .map_err(|e| VehicleError::new_err(e.0))
    }

    pub(crate) fn is_rigid(&self) -> bool {
        tipover::measures::evaluator::Evaluator::new(
            &self.file.vehicle,
            self.file.vehicle.straight(),
            &self.file.contacts,
        )
        .is_ok_and(|e| e.rigid_support().is_some())
    }
}

#[pymethods]
impl Vehicle {
    /// Read a vehicle file (TOML, at most 1 MiB).
    #[staticmethod]
    fn from_file(path: std::path::PathBuf) -> PyResult<Self> {
        let text = tipover_app::vehicle::read_text(&path, "vehicle file")
            .map_err(|e| VehicleError::new_err(e.0))?;
        Self::parse(&path.display().to_string(), &text)
    }

    /// A vehicle from the text of a vehicle file.
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        Self::parse("vehicle text", text)
    }

    /// A vehicle from a dictionary with the fields of a vehicle file (nested
    /// dictionaries for the tables, lists of dictionaries for `[[mass]]` and
    /// `[[tank]]`).
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut entries = 0usize;
        let table = dict_to_toml(d, "", 0, &mut entries)?;
        let text = toml::to_string(&toml::Value::Table(table))
            .map_err(|e| VehicleError::new_err(format!("vehicle dictionary: {e}")))?;
        Self::parse("vehicle dictionary", &text)
    }

    /// Pickled as its vehicle file's text (so that it can go to Dask
    /// workers in other processes).
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let from_toml = py.get_type::<Vehicle>().getattr("from_toml")?;
        Ok((from_toml, (self.text.clone(),)))
    }

    /// The vehicle's name.
    #[getter]
    fn name(&self) -> &str {
        &self.file.name
    }

    /// `"conventional"` or `"articulated"`.
    #[getter]
    fn kind(&self) -> &'static str {
        self.file.vehicle.kind_name()
    }

    /// Total mass, kg.
    #[getter]
    fn mass_kg(&self) -> f64 {
        self.file.vehicle.mass_kg()
    }

    /// True for a single rigid body on rigid contacts (the closed forms and
    /// the batch kernel apply); False with a joint, tyre springs or liquid.
    #[getter]
    fn rigid(&self) -> bool {
        self.is_rigid()
    }

    fn __repr__(&self) -> String {
        format!("Vehicle(name={:?}, kind={:?})", self.file.name, self.kind())
    }
}

/// A Python dictionary as a TOML table, the dotted path of each key kept
/// for messages; nesting and size bounded.
fn dict_to_toml(
    d: &Bound<'_, PyDict>,
    path: &str,
    depth: usize,
    entries: &mut usize,
) -> PyResult<toml::Table> {
    if depth > MAX_DICT_DEPTH {
        return Err(VehicleError::new_err(format!(
            "vehicle dictionary: `{path}` is nested more than {MAX_DICT_DEPTH} deep"
        )));
    }
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        *entries += 1;
        if *entries > MAX_DICT_ENTRIES {
            return Err(VehicleError::new_err(format!(
                "vehicle dictionary: more than {MAX_DICT_ENTRIES} entries"
            )));
        }
        let key: String = k.extract().map_err(|_| {
            VehicleError::new_err(format!(
                "vehicle dictionary: a key of `{path}` is not a string"
            ))
        })?;
        let here = if path.is_empty() {
            key.clone()
        } else {
            format!("{path}.{key}")
        };
        t.insert(key, py_to_toml(&v, &here, depth, entries)?);
    }
    Ok(t)
}

fn py_to_toml(
    v: &Bound<'_, PyAny>,
    path: &str,
    depth: usize,
    entries: &mut usize,
) -> PyResult<toml::Value> {
    use pyo3::types::{PyBool, PyFloat, PyInt, PyString};
    if let Ok(d) = v.cast::<PyDict>() {
        return Ok(toml::Value::Table(dict_to_toml(
            d,
            path,
            depth + 1,
            entries,
        )?));
    }
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        let i: i64 = v.extract().map_err(|_| {
            VehicleError::new_err(format!(
                "vehicle dictionary: `{path}` is an integer too large"
            ))
        })?;
        return Ok(toml::Value::Integer(i));
    }
    if v.is_instance_of::<PyFloat>() {
        let x: f64 = v.extract()?;
        return Ok(toml::Value::Float(x));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if let Ok(l) = v.cast::<PyList>() {
        let mut out = Vec::with_capacity(l.len().min(MAX_DICT_ENTRIES));
        for (i, item) in l.iter().enumerate() {
            *entries += 1;
            if *entries > MAX_DICT_ENTRIES {
                return Err(VehicleError::new_err(format!(
                    "vehicle dictionary: more than {MAX_DICT_ENTRIES} entries"
                )));
            }
            out.push(py_to_toml(
                &item,
                &format!("{path}[{i}]"),
                depth + 1,
                entries,
            )?);
        }
        return Ok(toml::Value::Array(out));
    }
    if v.is_instance_of::<pyo3::types::PyComplex>()
        || v.py()
            .import("numpy")?
            .call_method1("iscomplexobj", (v,))?
            .is_truthy()?
    {
        return Err(VehicleError::new_err(format!(
            "vehicle dictionary: `{path}` is a complex number; a vehicle field is a real number"
        )));
    }
    if let Ok(x) = v.extract::<f64>() {
        // numpy scalars and other numbers.
        return Ok(toml::Value::Float(x));
    }
    Err(VehicleError::new_err(format!(
        "vehicle dictionary: `{path}` has type {}; a vehicle field is a number, string, boolean, dictionary or list",
        v.get_type().name()?
    )))
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Vehicle>()?;
    m.add("VehicleError", m.py().get_type::<VehicleError>())?;
    Ok(())
}
