//! numpy arrays in and out: any float array-like in (lists, float32, non-contiguous views), float64
//! arrays out, every shape, dtype and finiteness problem a typed exception naming the expected shape.

use kin::nalgebra::{IsometryMatrix3, Matrix3, Rotation3, Translation3};
use numpy::ndarray::ArrayView2;
use numpy::{PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyDict;

/// `numpy.asarray`, `numpy.array` and `numpy.float64`, looked up once.
static NUMPY: PyOnceLock<(Py<PyAny>, Py<PyAny>, Py<PyAny>)> = PyOnceLock::new();

fn numpy_functions(py: Python<'_>) -> PyResult<&(Py<PyAny>, Py<PyAny>, Py<PyAny>)> {
    NUMPY.get_or_try_init(py, || {
        let np = py.import("numpy")?;
        Ok((np.getattr("asarray")?.unbind(), np.getattr("array")?.unbind(), np.getattr("float64")?.unbind()))
    })
}

/// A float64 array copied out of Python: its values in C order and its shape.
///
/// A copy (a few dozen bytes for one configuration) is cheaper than numpy's borrow tracking, and it
/// leaves nothing borrowed while the GIL is released.
#[derive(Debug, Clone)]
pub struct Floats {
    values: Vec<f64>,
    shape: Vec<usize>,
}

impl Floats {
    /// The shape.
    pub fn shape(&self) -> &[usize] {
        &self.shape
    }

    /// The values in C order (never fails; a `Result` so that callers read like numpy's).
    pub fn as_slice(&self) -> Result<&[f64], std::convert::Infallible> {
        Ok(&self.values)
    }
}

/// `obj` as float64 values in C order, with its shape.
///
/// Accepts numpy arrays and anything `numpy.asarray` reads (lists, tuples, scalars) whose dtype is a
/// float, signed or unsigned integer; `err` builds the exception (naming `what`) for anything else.
/// A C-contiguous, aligned float64 array is copied directly; anything else (other dtypes, strided
/// views, and the misaligned buffers that unpickling can give, as Dask's workers do) goes through a
/// new float64 copy made by `numpy.array`.
pub fn float_array(obj: &Bound<'_, PyAny>, what: &str, expected: &str, err: fn(String) -> PyErr) -> PyResult<Floats> {
    let copy = |a: &Bound<'_, PyArrayDyn<f64>>| -> PyResult<Floats> {
        let values = a.to_vec().map_err(|e| err(format!("{what}: {e}")))?;
        Ok(Floats { values, shape: a.shape().to_vec() })
    };
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>()
        && a.is_c_contiguous()
        && let Ok(values) = a.to_vec()
    {
        return Ok(Floats { values, shape: a.shape().to_vec() });
    }
    let py = obj.py();
    let (asarray, array, float64) = numpy_functions(py)?;
    let arr = asarray.bind(py).call1((obj,)).map_err(|e| {
        err(format!("{what}: expected a float array of shape {expected}, got an object numpy cannot read ({e})"))
    })?;
    let untyped =
        arr.cast::<PyUntypedArray>().map_err(|_| err(format!("{what}: expected a float array of shape {expected}")))?;
    let kind = untyped.dtype().kind();
    if !matches!(kind, b'f' | b'i' | b'u') {
        return Err(err(format!(
            "{what}: expected a float array of shape {expected}, got dtype {}",
            untyped.dtype().str().map(|s| s.to_string()).unwrap_or_else(|_| "?".to_owned())
        )));
    }
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", float64.bind(py))?;
    kwargs.set_item("order", "C")?;
    let converted = array.bind(py).call((arr,), Some(&kwargs))?;
    let typed = converted
        .cast_into::<PyArrayDyn<f64>>()
        .map_err(|_| err(format!("{what}: expected a float array of shape {expected}")))?;
    copy(&typed)
}

/// A shape as Python prints it: `(3,)`, `(2, 7)`.
pub fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!("({})", shape.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(", ")),
    }
}

/// A wrong-shape message: `q: expected shape (7,) or (m, 7), got (3, 2)`.
pub fn wrong_shape(what: &str, expected: &str, found: &[usize]) -> String {
    format!("{what}: expected shape {expected}, got {}", shape_text(found))
}

/// The first non-finite entry of `values` (a C-order array of shape `shape`), as its index text.
pub fn first_non_finite(values: &[f64], shape: &[usize]) -> Option<String> {
    let flat = values.iter().position(|x| !x.is_finite())?;
    let mut index = vec![0; shape.len()];
    let mut rest = flat;
    for (slot, &n) in index.iter_mut().zip(shape).rev() {
        *slot = rest % n.max(1);
        rest /= n.max(1);
    }
    Some(format!("[{}] = {}", index.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(", "), values[flat]))
}

/// A 4x4 row-major homogeneous matrix, written into `out` (16 values).
pub fn write_matrix(iso: &IsometryMatrix3<f64>, out: &mut [f64]) {
    let r = iso.rotation.matrix();
    let t = &iso.translation.vector;
    for i in 0..3 {
        out[4 * i] = r[(i, 0)];
        out[4 * i + 1] = r[(i, 1)];
        out[4 * i + 2] = r[(i, 2)];
        out[4 * i + 3] = t[i];
    }
    out[12] = 0.0;
    out[13] = 0.0;
    out[14] = 0.0;
    out[15] = 1.0;
}

/// How far a 3x3 matrix is from a rotation: the largest entry of `R^T R - I`.
fn orthonormality_error(r: &Matrix3<f64>) -> f64 {
    (r.transpose() * r - Matrix3::identity()).abs().max()
}

/// A rigid transform from 16 row-major values, checked: finite, the last row `(0, 0, 0, 1)`, the
/// rotation orthonormal (to 1e-6) with determinant +1. `what` names it in the message.
pub fn isometry_from_rows(m: &[f64], what: &str) -> Result<IsometryMatrix3<f64>, String> {
    if let Some(at) = first_non_finite(m, &[4, 4]) {
        return Err(format!("{what}: entry {at} is not finite"));
    }
    if m[12] != 0.0 || m[13] != 0.0 || m[14] != 0.0 || m[15] != 1.0 {
        return Err(format!(
            "{what}: the last row must be (0, 0, 0, 1), got ({}, {}, {}, {})",
            m[12], m[13], m[14], m[15]
        ));
    }
    let r = Matrix3::new(m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]);
    let error = orthonormality_error(&r);
    if error > 1e-6 || r.determinant() < 0.0 {
        return Err(format!(
            "{what}: the upper-left 3x3 block is not a rotation (|R^T R - I| = {error:.2e}, det = {:.6})",
            r.determinant()
        ));
    }
    Ok(IsometryMatrix3::from_parts(Translation3::new(m[3], m[7], m[11]), Rotation3::from_matrix_unchecked(r)))
}

/// A `(rows, cols)` view of `values`; the caller guarantees the length.
pub fn view2(values: &[f64], rows: usize, cols: usize) -> PyResult<ArrayView2<'_, f64>> {
    ArrayView2::from_shape((rows, cols), values).map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
}
