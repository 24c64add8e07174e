//! Python bindings of tipover: thin bindings over the application layer
//! (`tipover-app`), whose requests check the arguments and whose sweeps
//! compute, as for the `tipover` command line; so the numbers are the
//! CLI's. One module a topic: [`vehicle`], [`circle`], [`tilt`],
//! [`platform`], [`monitor`], [`terrain`], [`check`].
//!
//! Angles enter and leave in degrees (as in the CLI and the vehicle files);
//! inside, everything is SI. Heavy work releases the GIL and runs on
//! rayon's threads, writing straight into numpy arrays that numpy
//! allocated (so that an allocation that fails is a `MemoryError`, not an
//! abort). Bad input is a Python exception that names the argument or
//! field: `ValueError` for a value out of its limits, `TypeError` for one
//! of the wrong type (a complex number, None).

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyComplex, PyTuple};
use tipover_app::codes;
use tipover_app::RequestError;

mod check;
mod circle;
mod dynamic;
mod monitor;
mod platform;
mod terrain;
mod tilt;
mod vehicle;

pub(crate) use vehicle::Vehicle;

pub(crate) fn value_error(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

/// A request out of its limits, as Python says it (`radius = 0: ...`).
pub(crate) fn refused(e: RequestError) -> PyErr {
    value_error(e.for_python())
}

/// A real number: a float, an int or a numpy real scalar; a complex number
/// (whose imaginary part would be dropped) is a `TypeError`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Real(pub f64);

impl<'a, 'py> FromPyObject<'a, 'py> for Real {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        use pyo3::types::{PyFloat, PyInt};
        let complex = if obj.is_instance_of::<PyFloat>() || obj.is_instance_of::<PyInt>() {
            false
        } else {
            // Python's complex, and numpy's complex scalars (complex64 is
            // not a subclass of complex, and converts with a warning).
            obj.is_instance_of::<PyComplex>()
                || obj
                    .py()
                    .import("numpy")?
                    .call_method1("iscomplexobj", (obj,))?
                    .is_truthy()?
        };
        if complex {
            return Err(PyTypeError::new_err(
                "a complex number is not accepted: give a real number",
            ));
        }
        Ok(Real(obj.extract::<f64>()?))
    }
}

/// The real number of an optional argument.
pub(crate) fn real(x: Option<Real>) -> Option<f64> {
    x.map(|r| r.0)
}

/// A 1-D sequence of real numbers (a list, tuple, numpy array or a scalar),
/// at most `max` long. Complex numbers, None, strings and other objects are
/// a `TypeError` naming the argument; the values' limits are the request's.
pub(crate) fn floats(v: &Bound<'_, PyAny>, name: &str, max: usize) -> PyResult<Vec<f64>> {
    use numpy::{PyArrayMethods, PyUntypedArrayMethods};
    let arr = real_array(v, name)?;
    if arr.ndim() != 1 {
        return Err(value_error(format!(
            "{name}: a 1-D sequence is needed, this has {} dimensions",
            arr.ndim()
        )));
    }
    if arr.len() > max {
        return Err(value_error(format!(
            "{name}: {} values, more than the limit of {max}",
            arr.len()
        )));
    }
    Ok(arr.readonly().as_array().iter().copied().collect())
}

/// `v` as a C-contiguous float64 numpy array of at least one dimension, if
/// it holds real numbers (integers or floats).
pub(crate) fn real_array<'py>(
    v: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
    let not = |what: String| {
        PyTypeError::new_err(format!(
            "{name}: a sequence of real numbers is needed, {what}"
        ))
    };
    if v.is_none() {
        return Err(not("not None".into()));
    }
    let np = v.py().import("numpy")?;
    let raw = np
        .call_method1("asarray", (v,))
        .map_err(|e| not(format!("not this ({e})")))?;
    let kind: String = raw.getattr("dtype")?.getattr("kind")?.extract()?;
    match kind.as_str() {
        "f" | "i" | "u" => {}
        "c" => {
            return Err(not(
                "not complex numbers (their imaginary part would be dropped)".into(),
            ))
        }
        _ => {
            let dtype = raw.getattr("dtype")?.str()?.to_string();
            return Err(not(format!("not an array of {dtype}")));
        }
    }
    let arr = np.call_method1("ascontiguousarray", (raw, "float64"))?;
    let arr = np.call_method1("atleast_1d", (arr,))?;
    let arr = arr
        .cast_into::<numpy::PyArrayDyn<f64>>()
        .map_err(|_| not("not this".into()))?;
    Ok(arr)
}

/// An uninitialised numpy array of `shape`, allocated by numpy: an
/// allocation that fails is numpy's `MemoryError`, raised in Python (the
/// library's own constructors would panic on it).
pub(crate) fn empty<'py, T: numpy::Element, D: numpy::ndarray::Dimension>(
    py: Python<'py>,
    shape: &[usize],
) -> PyResult<Bound<'py, numpy::PyArray<T, D>>> {
    let np = py.import("numpy")?;
    let a = np.call_method1("empty", (PyTuple::new(py, shape)?, numpy::dtype::<T>(py)))?;
    Ok(a.cast_into::<numpy::PyArray<T, D>>()?)
}

/// tipover: rollover stability of agricultural tractors on slopes.
#[pymodule]
fn tipover(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    vehicle::register(m)?;
    circle::register(m)?;
    tilt::register(m)?;
    platform::register(m)?;
    monitor::register(m)?;
    terrain::register(m)?;
    dynamic::register(m)?;
    check::register(m)?;
    m.add("EDGE_NAMES", PyTuple::new(py, codes::EDGE_NAMES)?)?;
    m.add("SUPPORT_NAMES", PyTuple::new(py, codes::SUPPORT_NAMES)?)?;
    m.add("PART_NAMES", PyTuple::new(py, codes::PART_NAMES)?)?;
    m.add("OUTCOME_NAMES", PyTuple::new(py, codes::OUTCOME_NAMES)?)?;
    m.add("FIRST_NAMES", PyTuple::new(py, codes::FIRST_NAMES)?)?;
    m.add("TYRE_NAMES", PyTuple::new(py, codes::TYRE_NAMES)?)?;
    m.add("LEVEL_NAMES", PyTuple::new(py, codes::LEVEL_NAMES)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
