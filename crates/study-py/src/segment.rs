//! `Segment`: one segment of a `MotionSpline`, with its exact rational forms.

use crate::convert::{flat, read, to_numpy};
use crate::eval::Eval;
use crate::options::parse_frame;
use numpy::PyArrayDyn;
use pyo3::prelude::*;
use study_core::{ImageKind, Method, Motion, Segment};

/// One segment of a ``MotionSpline``, in Study coordinates: for ``method="cubic"`` the cubic
/// over ``[t_i, t_{i+1}]``, for ``method="qb"`` the quartic QB-curve ``C_i`` over
/// ``[t_{2i}, t_{2i+2}]`` (Definition 2).
///
/// Its evaluation methods use this segment alone, also at its end, where the spline itself
/// switches to the next segment: comparing two neighbours there checks the continuity at a
/// joint.
#[pyclass(name = "Segment", module = "study_kinematics", frozen)]
pub struct PySegment {
    pub(crate) inner: Segment<f64>,
    pub(crate) image: ImageKind,
    pub(crate) index: usize,
}

impl PySegment {
    fn with_eval<R>(&self, f: impl FnOnce(&Eval<'_, Motion<'_, f64>>) -> R) -> R {
        let motion = Motion::from_segments(core::slice::from_ref(&self.inner), self.image);
        f(&Eval { curve: &motion })
    }
}

#[pymethods]
impl PySegment {
    /// The segment's number ``i``.
    #[getter]
    fn index(&self) -> usize {
        self.index
    }

    /// Start, middle and end of the segment: ``(t_{2i}, t_{2i+1}, t_{2i+2})`` for ``"qb"``
    /// (the middle interpolates a pose), ``(t_i, (t_i + t_{i+1}) / 2, t_{i+1})`` for
    /// ``"cubic"``.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        to_numpy(py, vec![3], self.inner.knots().to_vec())
    }

    /// The construction that made the segment: ``"cubic"`` or ``"qb"``.
    #[getter]
    fn method(&self) -> &'static str {
        self.inner.method().name()
    }

    /// The construction's control points in Study coordinates (homogeneous: any scale): the
    /// paper's ``A_{i,0} ... A_{i,4}``, shape ``(5, 8)`` (``"qb"``), or the cubic's Bézier
    /// points, shape ``(4, 8)`` (``"cubic"``).
    #[getter]
    fn control_points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let cp = self.inner.control_points();
        to_numpy(py, vec![cp.len(), 8], flat(cp.to_vec()))
    }

    /// The Bézier control points of the segment's curve ``c(t)`` in P^7 as a quartic over the
    /// segment's interval, shape ``(5, 8)`` (a cubic is degree-elevated).
    #[getter]
    fn bezier_points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        to_numpy(py, vec![5, 8], flat(self.inner.bezier_points().to_vec()))
    }

    /// The motion's curve on Study's quadric as an exact rational Bézier curve over the
    /// segment: homogeneous control points, shape ``(5, 8)`` (``"qb"``: the QB-curve, degree
    /// 4) or ``(10, 8)`` (``"cubic"``: the projection of the cubic from G^u, degree 9).
    fn curve_on_quadric<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let c = self.inner.curve_on_quadric();
        to_numpy(py, vec![c.points().len(), 8], flat(c.points().to_vec()))
    }

    /// The path of each body point ``X`` (``(3,)`` or ``(..., 3)``) during this segment as an
    /// exact rational Bézier curve: homogeneous control points ``(w, w x, w y, w z)``, shape
    /// ``(9, 4)`` (``"qb"``, degree 8) or ``(7, 4)`` (``"cubic"``, degree 6), with the shape of
    /// ``X`` in front.
    #[allow(non_snake_case)]
    fn point_path_bezier<'py>(
        &self,
        py: Python<'py>,
        X: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let x = read(X, "X")?;
        let path = |p: &[f64; 3], k: usize| {
            let b = self.inner.point_path_bezier(*p);
            b.points()[k / 4][k % 4]
        };
        match self.inner.method() {
            Method::Cubic => {
                crate::functions::unary::<3, 28>(py, &x, "X", &[3], &[7, 4], |_, p| {
                    Ok(core::array::from_fn(|k| path(p, k)))
                })
            }
            Method::Qb => crate::functions::unary::<3, 36>(py, &x, "X", &[3], &[9, 4], |_, p| {
                Ok(core::array::from_fn(|k| path(p, k)))
            }),
        }
    }

    /// The poses of this segment at ``t`` in ``[t_{2i}, t_{2i+2}]``: ``S + (4, 4)``.
    fn matrices<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let t = read(t, "t")?;
        self.with_eval(|e| e.matrices(py, &t, None))
    }

    /// The homogeneous Study points of this segment: ``S + (8,)``.
    fn study<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let t = read(t, "t")?;
        self.with_eval(|e| e.study(py, &t, None))
    }

    /// The twists ``(ω, v)`` of this segment: ``S + (6,)``; ``frame`` as for
    /// ``MotionSpline.twists``.
    #[pyo3(signature = (t, frame = "spatial"))]
    fn twists<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
        frame: &str,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let body = parse_frame(frame)?;
        let t = read(t, "t")?;
        self.with_eval(|e| e.twists(py, &t, body))
    }

    fn __repr__(&self) -> String {
        let [a, m, b] = self.inner.knots();
        format!(
            "Segment(index={}, method={:?}, params=({a}, {m}, {b}))",
            self.index,
            self.inner.method().name()
        )
    }
}
