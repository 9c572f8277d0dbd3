//! The one place where numpy input is read and validated, and where results become numpy
//! arrays.
//!
//! Input of any dtype that holds real numbers (float64 and float32 directly, integers and
//! other floats through numpy) and any strides is read **once**, in logical (C) order, into
//! a `Vec<f64>`; nothing else copies it. Results are built in `Vec`s and handed to numpy
//! without copying (`PyArray::from_owned_array`), or, for large results of the batch
//! evaluations, written straight into an array that numpy allocated ([`write_result`]).

use numpy::ndarray::{ArrayD, IxDyn};
use numpy::prelude::*;
use numpy::{PyArrayDyn, PyReadonlyArrayDyn, PyUntypedArray};
use pyo3::exceptions::{PyMemoryError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyFloat, PyInt, PyTuple};

/// A real array read from Python: data in C order and the shape.
#[derive(Clone, Debug)]
pub struct Input {
    /// The entries, C order.
    pub data: Vec<f64>,
    /// The shape.
    pub shape: Vec<usize>,
}

/// Python's way of writing a shape: `(3, 4)`, `(3,)`, `()`.
pub fn shape_text(shape: &[usize]) -> String {
    match shape {
        [] => "()".to_owned(),
        [n] => format!("({n},)"),
        _ => {
            let parts: Vec<String> = shape.iter().map(usize::to_string).collect();
            format!("({})", parts.join(", "))
        }
    }
}

fn read_f64(a: &PyReadonlyArrayDyn<'_, f64>) -> Input {
    let v = a.as_array();
    Input {
        shape: v.shape().to_vec(),
        data: match v.as_slice() {
            Some(s) => s.to_vec(),
            None => v.iter().copied().collect(),
        },
    }
}

fn read_f32(a: &PyReadonlyArrayDyn<'_, f32>) -> Input {
    let v = a.as_array();
    Input {
        shape: v.shape().to_vec(),
        data: v.iter().map(|x| f64::from(*x)).collect(),
    }
}

/// Read `obj` (an array, a nested sequence or a number) as real numbers; `name` is the
/// argument's name for messages.
///
/// # Errors
/// `TypeError` for data that are not real numbers (complex, strings, objects), `ValueError`
/// for ragged sequences.
pub fn read(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Input> {
    if let Ok(a) = obj.extract::<PyReadonlyArrayDyn<'_, f64>>() {
        return Ok(read_f64(&a));
    }
    if let Ok(a) = obj.extract::<PyReadonlyArrayDyn<'_, f32>>() {
        return Ok(read_f32(&a));
    }
    if obj.is_instance_of::<PyFloat>() || obj.is_instance_of::<PyInt>() {
        if obj.is_instance_of::<PyBool>() {
            return Err(PyTypeError::new_err(format!(
                "expected real numbers for {name}, got a bool"
            )));
        }
        return Ok(Input {
            data: vec![obj.extract::<f64>()?],
            shape: Vec::new(),
        });
    }
    let py = obj.py();
    let np = py.import("numpy")?;
    let arr = np
        .call_method1("asarray", (obj,))
        .map_err(|e| PyValueError::new_err(format!("could not read {name} as an array: {e}")))?;
    let untyped = arr
        .cast::<PyUntypedArray>()
        .map_err(|_| PyTypeError::new_err(format!("could not read {name} as an array")))?;
    let dtype = untyped.dtype();
    let kind = dtype.kind();
    if !matches!(kind, b'f' | b'i' | b'u') {
        return Err(PyTypeError::new_err(format!(
            "expected real numbers for {name}, got an array of dtype {}",
            dtype.str()?
        )));
    }
    let converted = np.call_method1("asarray", (&arr, "float64"))?;
    let a = converted.extract::<PyReadonlyArrayDyn<'_, f64>>()?;
    Ok(read_f64(&a))
}

/// Read `obj` if it is not `None`.
///
/// # Errors
/// As [`read`].
pub fn read_optional(obj: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<Option<Input>> {
    match obj {
        Some(o) if !o.is_none() => read(o, name).map(Some),
        _ => Ok(None),
    }
}

impl Input {
    /// The shape without the last `core_ndim` axes.
    pub fn lead_of(&self, core_ndim: usize) -> &[usize] {
        &self.shape[..self.shape.len().saturating_sub(core_ndim)]
    }

    /// Exactly the shape `(N, core...)` with `N >= 0`; returns `N`.
    ///
    /// # Errors
    /// `ValueError` "expected {name} of shape {spec}, got {shape}".
    pub fn check_batch(&self, name: &str, core: &[usize], spec: &str) -> PyResult<usize> {
        if self.shape.len() != core.len() + 1 || self.shape[1..] != *core {
            return Err(shape_error(name, spec, &self.shape));
        }
        Ok(self.shape[0])
    }
}

/// `ValueError` "expected {name} of shape {spec}, got {shape}".
pub fn shape_error(name: &str, spec: &str, shape: &[usize]) -> PyErr {
    PyValueError::new_err(format!(
        "expected {name} of shape {spec}, got {}",
        shape_text(shape)
    ))
}

/// Check the trailing axes of `input` and return its leading shape.
///
/// # Errors
/// `ValueError` naming the expected shape.
pub fn leading_shape(input: &Input, name: &str, core: &[usize]) -> PyResult<Vec<usize>> {
    let k = core.len();
    let spec = core_spec(core);
    if input.shape.len() < k || input.shape[input.shape.len() - k..] != *core {
        return Err(shape_error(name, &spec, &input.shape));
    }
    Ok(input.lead_of(k).to_vec())
}

/// `"(..., 4, 4)"` for the core `[4, 4]`.
pub fn core_spec(core: &[usize]) -> String {
    let parts: Vec<String> = core.iter().map(usize::to_string).collect();
    format!("(..., {})", parts.join(", "))
}

/// Fixed-size items of an array whose trailing axes were checked: `data` chunked by `N`.
pub fn items<const N: usize>(data: &[f64]) -> &[[f64; N]] {
    data.as_chunks::<N>().0
}

/// The mutable counterpart of [`items`]: `data` chunked by `N` (a trailing remainder is left
/// out).
pub fn chunks_mut<T, const N: usize>(data: &mut [T]) -> &mut [[T; N]] {
    data.as_chunks_mut::<N>().0
}

/// The 4x4 matrix of a chunk of 16 numbers in C order.
pub fn matrix(c: &[f64; 16]) -> [[f64; 4]; 4] {
    core::array::from_fn(|i| core::array::from_fn(|j| c[4 * i + j]))
}

/// Numpy broadcasting of several leading shapes (right-aligned; sizes equal or 1).
///
/// # Errors
/// `ValueError` naming the operands and their leading shapes.
pub fn broadcast_shapes(shapes: &[(&str, &[usize])]) -> PyResult<Vec<usize>> {
    let ndim = shapes.iter().map(|(_, s)| s.len()).max().unwrap_or(0);
    let mut out = vec![1usize; ndim];
    for (_, s) in shapes {
        let pad = ndim - s.len();
        for (k, &d) in s.iter().enumerate() {
            let o = &mut out[pad + k];
            if *o == 1 {
                *o = d;
            } else if d != 1 && d != *o {
                let desc: Vec<String> = shapes
                    .iter()
                    .map(|(n, s)| format!("{n} {}", shape_text(s)))
                    .collect();
                return Err(PyValueError::new_err(format!(
                    "leading axes do not broadcast together: {}",
                    desc.join(", ")
                )));
            }
        }
    }
    Ok(out)
}

/// For every item of the broadcast shape `out`, the index of the item of an operand with
/// leading shape `lead` (C order).
#[derive(Clone, Debug)]
pub struct Broadcast {
    /// Per axis of `out`: the operand's item stride (0 where it is broadcast).
    strides: Vec<usize>,
    out: Vec<usize>,
}

impl Broadcast {
    /// The map for an operand of leading shape `lead` into the broadcast shape `out`.
    pub fn new(lead: &[usize], out: &[usize]) -> Self {
        let pad = out.len() - lead.len();
        let mut strides = vec![0usize; out.len()];
        let mut s = 1usize;
        for k in (0..lead.len()).rev() {
            strides[pad + k] = if lead[k] == 1 { 0 } else { s };
            s *= lead[k];
        }
        Self {
            strides,
            out: out.to_vec(),
        }
    }

    /// The operand's item for the output item `i`.
    #[inline]
    pub fn index(&self, mut i: usize) -> usize {
        let mut j = 0;
        for k in (0..self.out.len()).rev() {
            let d = self.out[k];
            j += (i % d) * self.strides[k];
            i /= d;
        }
        j
    }
}

/// A float64 numpy array of shape `shape` from a `Vec` in C order, without copying.
///
/// # Errors
/// `ValueError` if the length does not match (a bug of the binding, reported, not panicked).
pub fn to_numpy<'py>(
    py: Python<'py>,
    shape: Vec<usize>,
    data: Vec<f64>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let arr = ArrayD::from_shape_vec(IxDyn(&shape), data)
        .map_err(|e| PyValueError::new_err(format!("internal shape error: {e}")))?;
    Ok(PyArrayDyn::from_owned_array(py, arr))
}

/// A bool numpy array of shape `shape`, or a Python bool for the shape `()`.
///
/// # Errors
/// As [`to_numpy`].
pub fn to_numpy_bool<'py>(
    py: Python<'py>,
    shape: Vec<usize>,
    data: Vec<bool>,
) -> PyResult<Bound<'py, PyAny>> {
    if let (true, Some(b)) = (shape.is_empty(), data.first()) {
        return Ok(PyBool::new(py, *b).to_owned().into_any());
    }
    let arr = ArrayD::from_shape_vec(IxDyn(&shape), data)
        .map_err(|e| PyValueError::new_err(format!("internal shape error: {e}")))?;
    Ok(PyArrayDyn::from_owned_array(py, arr).into_any())
}

/// A float64 numpy array, or a Python float for the shape `()`.
///
/// # Errors
/// As [`to_numpy`].
pub fn to_numpy_or_float<'py>(
    py: Python<'py>,
    shape: Vec<usize>,
    data: Vec<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    if let (true, Some(x)) = (shape.is_empty(), data.first()) {
        return Ok(PyFloat::new(py, *x).into_any());
    }
    Ok(to_numpy(py, shape, data)?.into_any())
}

/// The number of items of `shape`, or `MemoryError` if it does not fit in `usize`.
///
/// # Errors
/// `MemoryError`.
pub fn checked_len(shape: &[usize]) -> PyResult<usize> {
    shape
        .iter()
        .try_fold(1usize, |n, &d| n.checked_mul(d))
        .ok_or_else(|| {
            PyMemoryError::new_err(format!(
                "a result of shape {} is too large",
                shape_text(shape)
            ))
        })
}

/// An empty `Vec` with room for `n` items, or `MemoryError` (never an abort of the process).
///
/// # Errors
/// `MemoryError`.
pub fn with_capacity<T>(n: usize) -> PyResult<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| PyMemoryError::new_err(format!("cannot allocate a result of {n} items")))?;
    Ok(v)
}

/// `n` copies of `fill`, or `MemoryError`.
///
/// # Errors
/// `MemoryError`.
pub fn filled<T: Clone>(fill: T, n: usize) -> PyResult<Vec<T>> {
    let mut v = with_capacity(n)?;
    v.resize(n, fill);
    Ok(v)
}

/// Results of at most this many numbers are built in a `Vec` (no Python call: the cheaper
/// way for one pose); larger ones are written into an array that numpy allocated.
pub const SMALL_RESULT: usize = 1 << 14;

/// A zero-filled float64 numpy array of shape `shape` for a result to be written into, or
/// `MemoryError`.
///
/// numpy allocates it (`numpy.zeros`: `calloc`, with a huge-page hint for large arrays), so
/// the OS hands out zeroed pages lazily and the evaluation writes each byte once, straight
/// into the array that is returned: no fill pass, no copy. (A `Vec` filled with zeros and
/// then handed over costs a second pass over the result and, for a result of 100 MB, a
/// small-page fault per 4 KiB: on a VM that tripled the time of a 1M-pose batch.)
///
/// # Errors
/// `MemoryError` if the result does not fit in memory (or in `isize` bytes).
pub fn zeros<'py>(py: Python<'py>, shape: &[usize]) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let n = checked_len(shape)?;
    if n.checked_mul(size_of::<f64>())
        .is_none_or(|bytes| isize::try_from(bytes).is_err())
    {
        return Err(PyMemoryError::new_err(format!(
            "a result of shape {} is too large",
            shape_text(shape)
        )));
    }
    let dims = PyTuple::new(py, shape)?;
    let arr = py.import("numpy")?.call_method1("zeros", (dims,))?;
    arr.cast_into::<PyArrayDyn<f64>>()
        .map_err(|_| PyTypeError::new_err("numpy.zeros did not return a float64 array"))
}

/// The float64 array of shape `shape` that `fill` writes, without the GIL, into storage of
/// that many numbers (C order): the caller's array `out` if given (written in place and
/// returned), else zeroed storage: a `Vec` handed to numpy for a small result, an array from
/// [`zeros`] for a large one (written in place). The outer error is Python's (allocation, a
/// bad `out`), the inner one `fill`'s.
///
/// # Errors
/// `MemoryError` if the result cannot be allocated; `TypeError` if `out` is not a float64
/// array, `ValueError` if it has another shape, is not C-contiguous or not writeable.
pub fn write_result<'py, E: Send>(
    py: Python<'py>,
    shape: &[usize],
    out: Option<&Bound<'py, PyAny>>,
    fill: impl FnOnce(&mut [f64]) -> Result<(), E> + Send,
) -> PyResult<Result<Bound<'py, PyArrayDyn<f64>>, E>> {
    if let Some(o) = out.filter(|o| !o.is_none()) {
        let arr = o
            .cast::<PyArrayDyn<f64>>()
            .map_err(|_| PyTypeError::new_err("out must be a numpy array of dtype float64"))?;
        if arr.shape() != shape {
            return Err(shape_error("out", &shape_text(shape), arr.shape()));
        }
        let mut view = arr.try_readwrite().map_err(|_| {
            PyValueError::new_err("out must be a writeable array not borrowed elsewhere")
        })?;
        let data = view
            .as_slice_mut()
            .map_err(|_| PyValueError::new_err("out must be C-contiguous"))?;
        let res = py.detach(|| fill(data));
        drop(view);
        return Ok(res.map(|()| arr.clone()));
    }
    let n = checked_len(shape)?;
    if n <= SMALL_RESULT {
        let mut v = filled(0.0, n)?;
        return match py.detach(|| fill(&mut v)) {
            Ok(()) => to_numpy(py, shape.to_vec(), v).map(Ok),
            Err(e) => Ok(Err(e)),
        };
    }
    let arr = zeros(py, shape)?;
    let res = {
        let mut view = arr.try_readwrite()?;
        let out = view.as_slice_mut()?;
        py.detach(|| fill(out))
    };
    Ok(res.map(|()| arr))
}

/// `shape` followed by `core`.
pub fn with_core(shape: &[usize], core: &[usize]) -> Vec<usize> {
    let mut s = shape.to_vec();
    s.extend_from_slice(core);
    s
}

/// Flatten `Vec<[f64; N]>` without copying.
pub fn flat<const N: usize>(v: Vec<[f64; N]>) -> Vec<f64> {
    v.into_flattened()
}

/// Flatten `Vec<[[f64; N]; M]>` without copying.
pub fn flat2<const N: usize, const M: usize>(v: Vec<[[f64; N]; M]>) -> Vec<f64> {
    v.into_flattened().into_flattened()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_print_like_python() {
        assert_eq!(shape_text(&[]), "()");
        assert_eq!(shape_text(&[3]), "(3,)");
        assert_eq!(shape_text(&[3, 4]), "(3, 4)");
    }

    #[test]
    fn broadcasting_maps_items() {
        let b = Broadcast::new(&[3, 1], &[3, 2]);
        assert_eq!(
            (0..6).map(|i| b.index(i)).collect::<Vec<_>>(),
            [0, 0, 1, 1, 2, 2]
        );
        let b = Broadcast::new(&[2], &[3, 2]);
        assert_eq!(
            (0..6).map(|i| b.index(i)).collect::<Vec<_>>(),
            [0, 1, 0, 1, 0, 1]
        );
        let b = Broadcast::new(&[], &[3]);
        assert_eq!((0..3).map(|i| b.index(i)).collect::<Vec<_>>(), [0, 0, 0]);
    }
}
