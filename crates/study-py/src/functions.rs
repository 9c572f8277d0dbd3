//! Study's mapping and the biquaternion algebra as numpy functions.
//!
//! Every function takes one item or a batch (any leading axes) and answers at the same rank;
//! two-operand functions broadcast their leading axes like numpy. Input is read once
//! ([`crate::convert`]), the computation runs without the GIL, and errors of the core become
//! [`crate::errors`] exceptions.

use crate::convert::{
    Broadcast, Input, broadcast_shapes, checked_len, flat, items, leading_shape, matrix, read,
    read_optional, to_numpy, to_numpy_bool, to_numpy_or_float, with_capacity, with_core,
};
use crate::errors::{item_error, to_py};
use numpy::PyArrayDyn;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use study_core::{
    Biquaternion, Displacement, Error, FrameChange, Quaternion, algebra::study,
    default_rigidity_tolerance,
};

/// A float64 numpy array.
type Array<'py> = Bound<'py, PyArrayDyn<f64>>;

/// The 16 entries of a 4x4 matrix, C order.
pub fn flat16(m: &[[f64; 4]; 4]) -> [f64; 16] {
    core::array::from_fn(|k| m[k / 4][k % 4])
}

/// Apply `f` to every item of `input` (trailing axes `core_in`, `I` numbers each), without
/// the GIL; the result has the leading shape of `input` and the trailing axes `core_out`.
pub(crate) fn unary<'py, const I: usize, const O: usize>(
    py: Python<'py>,
    input: &Input,
    name: &str,
    core_in: &[usize],
    core_out: &[usize],
    f: impl Fn(usize, &[f64; I]) -> Result<[f64; O], Error> + Send + Sync,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let lead = leading_shape(input, name, core_in)?;
    let xs = items::<I>(&input.data);
    let mut out = with_capacity::<[f64; O]>(xs.len())?;
    let res: Result<Vec<[f64; O]>, (usize, Error)> = py.detach(|| {
        for (i, x) in xs.iter().enumerate() {
            out.push(f(i, x).map_err(|e| (i, e))?);
        }
        Ok(out)
    });
    match res {
        Ok(v) => to_numpy(py, with_core(&lead, core_out), flat(v)),
        Err((i, e)) => Err(item_error(py, &e, name, i, !lead.is_empty())),
    }
}

/// Validate `(..., 4, 4)` poses as displacements (errors name the item as the pose index;
/// `prefix` is put before the core's message).
pub(crate) fn displacements(
    py: Python<'_>,
    input: &Input,
    name: &str,
    tol: f64,
    prefix: &str,
) -> PyResult<(Vec<usize>, Vec<Displacement<f64>>)> {
    let lead = leading_shape(input, name, &[4, 4])?;
    let ms = items::<16>(&input.data);
    let res: Result<Vec<Displacement<f64>>, Error> = py.detach(|| {
        ms.iter()
            .enumerate()
            .map(|(i, m)| Displacement::from_matrix_with_tolerance(&matrix(m), tol, i))
            .collect()
    });
    res.map(|d| (lead, d))
        .map_err(|e| to_py(py, &e, prefix, None))
}

/// The rigidity tolerance: the core's default, or the user's (which must be >= 0).
pub(crate) fn rigidity_tolerance(tol: Option<f64>) -> PyResult<f64> {
    match tol {
        None => Ok(default_rigidity_tolerance()),
        Some(t) if t >= 0.0 && t.is_finite() => Ok(t),
        Some(t) => Err(PyValueError::new_err(format!(
            "tol must be a finite number >= 0, got {t}"
        ))),
    }
}

/// Study's mapping, eqs. (4) and (5): the Study point of each pose.
///
/// ``T`` has shape ``(4, 4)`` or ``(..., 4, 4)`` (the usual ``[[R, p], [0, 0, 0, 1]]``, any
/// real dtype and strides); the result has shape ``(8,)`` or ``(..., 8)``, in the paper's
/// order ``a0..a7`` (scalar first), normalised to ``|(a0, a1, a2, a3)| = 1`` with the
/// largest-magnitude primal component positive.
///
/// A pose whose rotation block is not orthonormal within ``tol`` (default 1e-6), whose last
/// row is not ``(0, 0, 0, 1)``, that is mirrored or has NaN entries raises ``PoseError``
/// naming the pose's index (counted over the flattened batch).
#[pyfunction]
#[pyo3(signature = (T, *, tol = None))]
#[allow(non_snake_case)]
pub fn study_from_matrix<'py>(
    py: Python<'py>,
    T: &Bound<'py, PyAny>,
    tol: Option<f64>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let tol = rigidity_tolerance(tol)?;
    let input = read(T, "T")?;
    unary::<16, 8>(py, &input, "T", &[4, 4], &[8], |i, m| {
        let d = Displacement::from_matrix_with_tolerance(&matrix(m), tol, i)?;
        Ok(Biquaternion::from_displacement(&d).to_array())
    })
}

/// The inverse of Study's mapping, eq. (7) (with the corrected entry ``m31``): the pose of
/// each Study point.
///
/// ``a`` has shape ``(8,)`` or ``(..., 8)`` and may be any nonzero representative (any scale,
/// either sign); the result has shape ``(4, 4)`` or ``(..., 4, 4)``. A point off Study's
/// quadric gives the pose of its projection ``(p, d - (p.d / |p|^2) p)``. NaN or zero
/// coordinates and points of the exceptional 3-space ``G^u`` (``a0 = a1 = a2 = a3 = 0``) raise
/// ``StudyPointError``.
#[pyfunction]
pub fn matrix_from_study<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let input = read(a, "a")?;
    unary::<8, 16>(py, &input, "a", &[8], &[4, 4], |_, x| {
        Ok(flat16(&Biquaternion::from_array(*x).to_matrix()?))
    })
}

/// The normalised representative of each Study point: ``|(a0, a1, a2, a3)| = 1``, the
/// largest-magnitude primal component positive (the form ``study_from_matrix`` returns).
///
/// Raises ``StudyPointError`` for NaN or zero coordinates and for points of ``G^u``.
#[pyfunction]
pub fn normalize<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let input = read(a, "a")?;
    unary::<8, 8>(py, &input, "a", &[8], &[8], |_, x| {
        Ok(Biquaternion::from_array(*x).normalized()?.to_array())
    })
}

/// ``<a, a> / |a|^2``: the relative residual of Study's quadric, eq. (6) (zero on ``M6``).
///
/// ``(8,)`` gives a float, ``(..., 8)`` an array of shape ``(...)``.
#[pyfunction]
pub fn quadric_residual<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let input = read(a, "a")?;
    let lead = leading_shape(&input, "a", &[8])?;
    let xs = items::<8>(&input.data);
    let v: Vec<f64> = py.detach(|| {
        xs.iter()
            .map(|x| Biquaternion::from_array(*x).quadric_residual())
            .collect()
    });
    to_numpy_or_float(py, lead, v)
}

/// The biquaternion conjugate ``ā = (a0, -a1, -a2, -a3, a4, -a5, -a6, -a7)`` (section 1),
/// for ``(8,)`` or ``(..., 8)``. The Study point of the inverse pose.
#[pyfunction]
pub fn conjugate<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let input = read(a, "a")?;
    unary::<8, 8>(py, &input, "a", &[8], &[8], |_, x| {
        Ok(Biquaternion::from_array(*x).conjugate().to_array())
    })
}

/// The e-conjugate ``a_e = p - d e = (a0, a1, a2, a3, -a4, -a5, -a6, -a7)`` (section 1), for
/// ``(8,)`` or ``(..., 8)``.
#[pyfunction]
pub fn e_conjugate<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let input = read(a, "a")?;
    unary::<8, 8>(py, &input, "a", &[8], &[8], |_, x| {
        Ok(Biquaternion::from_array(*x).e_conjugate().to_array())
    })
}

/// Broadcast two operands over their leading axes and apply `f` to each pair without the GIL.
/// Errors are attributed to operand `a`.
#[allow(clippy::too_many_arguments)]
fn binary<R: Send, const A: usize, const B: usize>(
    py: Python<'_>,
    a: &Input,
    an: &str,
    acore: &[usize],
    b: &Input,
    bn: &str,
    bcore: &[usize],
    f: impl Fn(&[f64; A], &[f64; B]) -> Result<R, Error> + Send + Sync,
) -> PyResult<(Vec<usize>, Vec<R>)> {
    let la = leading_shape(a, an, acore)?;
    let lb = leading_shape(b, bn, bcore)?;
    let out = broadcast_shapes(&[(an, &la), (bn, &lb)])?;
    let (ma, mb) = (Broadcast::new(&la, &out), Broadcast::new(&lb, &out));
    let (xa, xb) = (items::<A>(&a.data), items::<B>(&b.data));
    let n = checked_len(&out)?;
    let mut v = with_capacity::<R>(n)?;
    let res: Result<Vec<R>, (usize, Error)> = py.detach(|| {
        for i in 0..n {
            let ia = ma.index(i);
            v.push(f(&xa[ia], &xb[mb.index(i)]).map_err(|e| (ia, e))?);
        }
        Ok(v)
    });
    match res {
        Ok(v) => Ok((out, v)),
        Err((i, e)) => Err(item_error(py, &e, an, i, !la.is_empty())),
    }
}

/// The symmetric bilinear form of Study's quadric, eq. (6):
/// ``<a, b> = ½ (a0 b4 + a1 b5 + a2 b6 + a3 b7 + a4 b0 + a5 b1 + a6 b2 + a7 b3)``, so that
/// ``<a, a> = 0`` is the quadric's equation.
///
/// ``a`` and ``b`` have shapes ``(..., 8)`` whose leading axes broadcast; two ``(8,)`` give a
/// float.
#[pyfunction]
pub fn bilinear<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let (a, b) = (read(a, "a")?, read(b, "b")?);
    let (shape, v) = binary::<f64, 8, 8>(py, &a, "a", &[8], &b, "b", &[8], |x, y| {
        Ok(study::bilinear(x, y))
    })?;
    to_numpy_or_float(py, shape, v)
}

/// The biquaternion product ``a b`` (Hamilton quaternions, ``e² = 0``), broadcasting over
/// leading axes.
///
/// Study's mapping reverses composition: the pose ``T_b @ T_a`` ("first a, then b") has the
/// Study point ``multiply(a, b)``.
#[pyfunction]
pub fn multiply<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (a, b) = (read(a, "a")?, read(b, "b")?);
    let (shape, v) = binary::<[f64; 8], 8, 8>(py, &a, "a", &[8], &b, "b", &[8], |x, y| {
        Ok((Biquaternion::from_array(*x) * Biquaternion::from_array(*y)).to_array())
    })?;
    to_numpy(py, with_core(&shape, &[8]), flat(v))
}

/// The action of Study points on points, eq. (8) (with the bar, ERRATA E2):
/// ``y* = ā y a_e``, the displacement of eq. (7) applied to Euclidean points.
///
/// ``a`` has shape ``(..., 8)``, ``X`` shape ``(..., 3)``; leading axes broadcast, so
/// ``(8,)`` with ``(K, 3)`` gives ``(K, 3)``. Points of ``G^u`` raise ``StudyPointError``.
#[pyfunction]
#[allow(non_snake_case)]
pub fn transform_points<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    X: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (a, x) = (read(a, "a")?, read(X, "X")?);
    let (shape, v) = binary::<[f64; 3], 8, 3>(py, &a, "a", &[8], &x, "X", &[3], |s, p| {
        Biquaternion::from_array(*s).transform_point(*p)
    })?;
    to_numpy(py, with_core(&shape, &[3]), flat(v))
}

/// A change of coordinates, eqs. (9)–(11): the Study point of ``F @ T @ G`` from the Study
/// point ``a`` of ``T``, i.e. ``𝔖(G) · a · 𝔖(F)`` (a new fixed frame ``F``, a new moving
/// frame ``G``; both default to the identity).
///
/// ``a`` has shape ``(..., 8)``, ``fixed`` and ``moving`` shapes ``(..., 4, 4)``; all leading
/// axes broadcast. The result is homogeneous (the scale of ``a``).
#[pyfunction]
#[pyo3(signature = (a, *, fixed = None, moving = None))]
pub fn change_frames<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    fixed: Option<&Bound<'py, PyAny>>,
    moving: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let a = read(a, "a")?;
    let la = leading_shape(&a, "a", &[8])?;
    let tol = default_rigidity_tolerance();
    let frames = |obj: Option<&Bound<'py, PyAny>>, name: &str| -> PyResult<_> {
        match read_optional(obj, name)? {
            Some(input) => displacements(py, &input, name, tol, &format!("{name}: ")),
            None => Ok((Vec::new(), vec![Displacement::identity()])),
        }
    };
    let (lf, fs) = frames(fixed, "fixed")?;
    let (lg, gs) = frames(moving, "moving")?;
    let out = broadcast_shapes(&[("a", &la), ("fixed", &lf), ("moving", &lg)])?;
    let (ma, mf, mg) = (
        Broadcast::new(&la, &out),
        Broadcast::new(&lf, &out),
        Broadcast::new(&lg, &out),
    );
    let xs = items::<8>(&a.data);
    let n = checked_len(&out)?;
    let mut v = with_capacity::<[f64; 8]>(n)?;
    let v: Vec<[f64; 8]> = py.detach(|| {
        for i in 0..n {
            let tau = FrameChange::new(&fs[mf.index(i)], &gs[mg.index(i)]);
            v.push(tau.apply_array(&xs[ma.index(i)]));
        }
        v
    });
    to_numpy(py, with_core(&out, &[8]), flat(v))
}

/// Theorem 2 (a): whether the Study points ``a`` and ``b`` are conjugate with respect to Study's
/// quadric (``<a, b> = 0``: the line through them lies on ``M6``), within the relative
/// tolerance ``|<a, b>| <= tol |a| |b|``. For two poses this holds iff they differ by a pure
/// rotation or a pure translation.
///
/// Leading axes broadcast; two ``(8,)`` give a bool.
#[pyfunction]
#[pyo3(signature = (a, b, *, tol = 1e-9))]
pub fn is_conjugate<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    tol: f64,
) -> PyResult<Bound<'py, PyAny>> {
    if !(tol >= 0.0) {
        return Err(PyValueError::new_err(format!(
            "tol must be >= 0, got {tol}"
        )));
    }
    let (a, b) = (read(a, "a")?, read(b, "b")?);
    let (shape, v) = binary::<bool, 8, 8>(py, &a, "a", &[8], &b, "b", &[8], |x, y| {
        Ok(study::is_conjugate(
            &Biquaternion::from_array(*x),
            &Biquaternion::from_array(*y),
            tol,
        ))
    })?;
    to_numpy_bool(py, shape, v)
}

/// The Study point of the pose with rotation quaternion ``q`` and translation ``p``.
///
/// ``q = (w, x, y, z)`` is the usual rotation quaternion, scalar first (``R v = q v q̄``; any
/// nonzero scale), shape ``(..., 4)``; ``p`` has shape ``(..., 3)`` (default zero). Leading
/// axes broadcast. The paper's Euler parameters ``(a0..a3)`` are the conjugate of ``q``.
#[pyfunction]
#[pyo3(signature = (q, p = None))]
pub fn study_from_quaternion<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    p: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let q = read(q, "q")?;
    let p = read_optional(p, "p")?.unwrap_or(Input {
        data: vec![0.0; 3],
        shape: vec![3],
    });
    let (shape, v) = binary::<[f64; 8], 4, 3>(py, &q, "q", &[4], &p, "p", &[3], |q, p| {
        let d = Displacement::from_rotation_translation(Quaternion::from_array(*q), *p)?;
        Ok(Biquaternion::from_displacement(&d).to_array())
    })?;
    to_numpy(py, with_core(&shape, &[8]), flat(v))
}

/// The rotation quaternion and translation of each Study point: ``(q, p)`` with ``q`` the
/// usual unit rotation quaternion ``(w, x, y, z)``, ``w >= 0`` (shape ``(..., 4)``), and
/// ``p`` the translation (shape ``(..., 3)``).
///
/// Raises ``StudyPointError`` for NaN or zero coordinates and points of ``G^u``.
#[pyfunction]
pub fn quaternion_from_study<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
) -> PyResult<(Array<'py>, Array<'py>)> {
    let input = read(a, "a")?;
    let lead = leading_shape(&input, "a", &[8])?;
    let xs = items::<8>(&input.data);
    type Split = (Vec<[f64; 4]>, Vec<[f64; 3]>);
    let res: Result<Split, (usize, Error)> = py.detach(|| {
        let mut qs = Vec::with_capacity(xs.len());
        let mut ps = Vec::with_capacity(xs.len());
        for (i, x) in xs.iter().enumerate() {
            let d = Biquaternion::from_array(*x)
                .to_displacement()
                .map_err(|e| (i, e))?;
            qs.push(d.rotation_quaternion().to_array());
            ps.push(d.translation());
        }
        Ok((qs, ps))
    });
    match res {
        Ok((qs, ps)) => Ok((
            to_numpy(py, with_core(&lead, &[4]), flat(qs))?,
            to_numpy(py, with_core(&lead, &[3]), flat(ps))?,
        )),
        Err((i, e)) => Err(item_error(py, &e, "a", i, !lead.is_empty())),
    }
}

/// The Study point of a unit dual quaternion in pytransform3d's convention
/// ``(pw, px, py, pz, qw, qx, qy, qz)`` (real part ``p`` = rotation quaternion, dual part
/// ``q = ½ t p``): its conjugate (the paper's ``a`` is the conjugate of the usual dual
/// quaternion), normalised as ``study_from_matrix`` normalises.
#[pyfunction]
pub fn study_from_dual_quaternion<'py>(
    py: Python<'py>,
    dq: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let input = read(dq, "dq")?;
    unary::<8, 8>(py, &input, "dq", &[8], &[8], |_, x| {
        Ok(Biquaternion::from_array(*x)
            .conjugate()
            .normalized()?
            .to_array())
    })
}

/// The unit dual quaternion ``(pw, px, py, pz, qw, qx, qy, qz)`` (pytransform3d's convention)
/// of each Study point: the conjugate of its normalised representative. A point off the
/// quadric is projected onto it first (as ``matrix_from_study`` does), so the result is always
/// a unit dual quaternion.
#[pyfunction]
pub fn dual_quaternion_from_study<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let input = read(a, "a")?;
    unary::<8, 8>(py, &input, "a", &[8], &[8], |_, x| {
        let d = Biquaternion::from_array(*x).to_displacement()?;
        Ok(Biquaternion::from_displacement(&d).conjugate().to_array())
    })
}
