//! `MotionSpline`: a spline motion (the default cubic, or the paper's Algorithm 1) as a frozen
//! Python class, safe to share between threads.

use crate::convert::{flat2, items, matrix, read, read_optional, shape_text, to_numpy};
use crate::errors::{format_error, to_py};
use crate::eval::Eval;
use crate::functions::{displacements, rigidity_tolerance};
use crate::options::{
    continuity_name, end_to_py, image_name, parameter_rule, parse_continuity, parse_ends,
    parse_frame, parse_image, parse_method, positive_tolerance,
};
use crate::segment::PySegment;
use numpy::PyArrayDyn;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use study_core::features::serde_forms::MotionForm;
use study_core::motion::quality::DEFAULT_MAX_SPEED_RATIO;
use study_core::{
    Construction, CubicOptions, Displacement, Error, Method, MotionCurve, MotionOptions,
    MotionSpline, OwnedConstruction, QbOptions,
};

/// A rational spline motion through given poses.
///
/// ``poses`` has shape ``(N, 4, 4)`` (usual ``[[R, p], [0, 0, 0, 1]]`` matrices). ``params`` are
/// the parameters ``t_0 < ... < t_{N-1}`` of the poses: an array of shape ``(N,)``, ``None`` or
/// ``"uniform"`` for ``t_i = i``, or ``"chord"`` for chord length in SE(3) (rotation angle in
/// radians plus distance divided by ``length_scale``).
///
/// ``method`` chooses the construction:
///
/// * ``"cubic"`` (the default, N >= 2): a C^2 cubic spline of the poses' Study points in the
///   image space, made a motion by eq. (7) (the projection onto Study's quadric from G^u).
///   ``ends`` holds it at the ends: ``"not-a-knot"`` (default), ``"natural"``, ``"rest"``
///   (zero velocity: rest-to-rest), ``"periodic"`` (closed motions: the last pose must equal
///   the first, to ``closure_tolerance``), or a pair ``(start, end)`` of these or of given
///   spatial twists ``(wx, wy, wz, vx, vy, vz)``. No conditions on the poses: pure rotations,
///   translations, spherical and planar data all work.
/// * ``"qb"`` (N >= 3): the paper's Algorithm 1. ``continuity`` is ``"C1"`` (default) or
///   ``"GC1"``; ``design_parameters`` of shape ``(N_joints, 2)`` give ``[s_{i,3}, s_{i+1,1}]``
///   per joint; ``end_poses`` of shape ``(2, 4, 4)`` the poses of the end control points;
///   ``image`` is ``"auto"`` (S^3 for spherical, Z^3 for planar data, M6 otherwise),
///   ``"study"``, ``"sphere"`` or ``"cylinder"``; ``tolerance`` is that of the conditions
///   (17), ``image_tolerance`` that of recognising spherical and planar data.
///
/// Options of the other construction raise ``ValueError``. ``rigidity_tolerance`` is that of
/// checking the poses. ``max_speed_ratio`` (default 25) rejects a motion whose speed anywhere
/// exceeds that many times the chord of its knot interval (``DegenerateError``, kind
/// ``"MotionSwings"``): Algorithm 1 loops where the relative screws of consecutive poses change
/// handedness; the cubic comes near G^u where consecutive poses are nearly a half turn apart.
/// ``None`` accepts every motion the construction builds.
///
/// The motion interpolates every pose at its parameter, is rational on each segment (point
/// paths of degree 6 for the cubic, 8 for Algorithm 1) and invariant under changes of the
/// fixed and moving frames (CTI). Immutable and safe to evaluate from several threads.
#[pyclass(name = "MotionSpline", module = "study_kinematics", frozen)]
pub struct PyMotionSpline {
    inner: MotionSpline<f64>,
}

impl PyMotionSpline {
    fn eval(&self) -> Eval<'_, MotionSpline<f64>> {
        Eval { curve: &self.inner }
    }

    fn from_inner(inner: MotionSpline<f64>) -> Self {
        Self { inner }
    }

    /// The core motion (for the bindings of other modules, e.g. `retime`).
    pub(crate) fn core(&self) -> &MotionSpline<f64> {
        &self.inner
    }
}

/// The `study-motion` JSON text of `m`: compact, or pretty with `indent` spaces.
fn write_json(m: &MotionSpline<f64>, indent: Option<usize>) -> serde_json::Result<String> {
    use serde::Serialize;
    match indent {
        None => serde_json::to_string(m),
        Some(n) => {
            let pad = vec![b' '; n];
            let mut out = Vec::new();
            let fmt = serde_json::ser::PrettyFormatter::with_indent(&pad);
            let mut ser = serde_json::Serializer::with_formatter(&mut out, fmt);
            m.serialize(&mut ser)?;
            // serde_json writes UTF-8 only.
            Ok(String::from_utf8_lossy(&out).into_owned())
        }
    }
}

#[pymethods]
impl PyMotionSpline {
    #[new]
    #[pyo3(signature = (
        poses,
        params = None,
        *,
        method = "cubic",
        ends = None,
        closure_tolerance = None,
        continuity = None,
        design_parameters = None,
        end_poses = None,
        image = None,
        length_scale = 1.0,
        tolerance = None,
        image_tolerance = None,
        rigidity_tolerance = None,
        max_speed_ratio = Some(DEFAULT_MAX_SPEED_RATIO),
    ))]
    #[pyo3(
        text_signature = "(poses, params=None, *, method=\"cubic\", ends=None, closure_tolerance=None, continuity=None, design_parameters=None, end_poses=None, image=None, length_scale=1.0, tolerance=None, image_tolerance=None, rigidity_tolerance=None, max_speed_ratio=25.0)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        poses: &Bound<'_, PyAny>,
        params: Option<&Bound<'_, PyAny>>,
        method: &str,
        ends: Option<&Bound<'_, PyAny>>,
        closure_tolerance: Option<f64>,
        continuity: Option<&str>,
        design_parameters: Option<&Bound<'_, PyAny>>,
        end_poses: Option<&Bound<'_, PyAny>>,
        image: Option<&str>,
        length_scale: f64,
        tolerance: Option<f64>,
        image_tolerance: Option<f64>,
        rigidity_tolerance: Option<f64>,
        max_speed_ratio: Option<f64>,
    ) -> PyResult<Self> {
        if let Some(r) = max_speed_ratio
            && !(r > 0.0)
        {
            return Err(PyValueError::new_err(format!(
                "max_speed_ratio must be a number > 0 or None, got {r}"
            )));
        }
        let method = parse_method(method)?;
        let design_parameters = design_parameters.filter(|d| !d.is_none());
        let end_poses = end_poses.filter(|e| !e.is_none());
        let ends = ends.filter(|e| !e.is_none());
        // Options of the other construction are an error, not silently ignored.
        let foreign: Vec<&str> = match method {
            Method::Cubic => [
                ("continuity", continuity.is_some()),
                ("design_parameters", design_parameters.is_some()),
                ("end_poses", end_poses.is_some()),
                ("image", image.is_some()),
                ("tolerance", tolerance.is_some()),
                ("image_tolerance", image_tolerance.is_some()),
            ]
            .into_iter()
            .filter_map(|(n, given)| given.then_some(n))
            .collect(),
            Method::Qb => [
                ("ends", ends.is_some()),
                ("closure_tolerance", closure_tolerance.is_some()),
            ]
            .into_iter()
            .filter_map(|(n, given)| given.then_some(n))
            .collect(),
        };
        if !foreign.is_empty() {
            let other = match method {
                Method::Cubic => "qb",
                Method::Qb => "cubic",
            };
            return Err(PyValueError::new_err(format!(
                "{} {} of method=\"{other}\", not of method=\"{}\"",
                foreign.join(", "),
                if foreign.len() == 1 {
                    "is an option"
                } else {
                    "are options"
                },
                method.name()
            )));
        }
        let rigidity = self::rigidity_tolerance(rigidity_tolerance)?;
        let poses_in = read(poses, "poses")?;
        poses_in.check_batch("poses", &[4, 4], "(N, 4, 4)")?;
        let (rule, knots) = parameter_rule(params, length_scale)?;

        let construction = match method {
            Method::Cubic => {
                let mut cubic = match ends {
                    None => CubicOptions::default(),
                    Some(e) => parse_ends(e)?,
                };
                cubic.closure_tolerance = positive_tolerance(
                    "closure_tolerance",
                    closure_tolerance,
                    cubic.closure_tolerance,
                )?;
                OwnedConstruction::Cubic(cubic)
            }
            Method::Qb => {
                let defaults = QbOptions::<f64>::default();
                let design = match read_optional(design_parameters, "design_parameters")? {
                    Some(d) => {
                        d.check_batch("design_parameters", &[2], "(N_joints, 2)")?;
                        Some(items::<2>(&d.data).to_vec())
                    }
                    None => None,
                };
                let end_poses = match read_optional(end_poses, "end_poses")? {
                    Some(e) => {
                        e.check_batch("end_poses", &[4, 4], "(2, 4, 4)")?;
                        if e.shape[0] != 2 {
                            return Err(PyValueError::new_err(format!(
                                "expected end_poses of shape (2, 4, 4), got {}",
                                shape_text(&e.shape)
                            )));
                        }
                        let (_, d) = displacements(py, &e, "end_poses", rigidity, "end_poses: ")?;
                        Some([d[0], d[1]])
                    }
                    None => None,
                };
                OwnedConstruction::Qb {
                    continuity: parse_continuity(continuity.unwrap_or("C1"))?,
                    design_parameters: design,
                    end_poses,
                    image: parse_image(image.unwrap_or("auto"))?,
                    tolerance: positive_tolerance("tolerance", tolerance, defaults.tolerance)?,
                    image_tolerance: positive_tolerance(
                        "image_tolerance",
                        image_tolerance,
                        defaults.image_tolerance,
                    )?,
                }
            }
        };

        let ms = items::<16>(&poses_in.data);
        let built = py.detach(|| {
            let poses = ms
                .iter()
                .enumerate()
                .map(|(i, m)| Displacement::from_matrix_with_tolerance(&matrix(m), rigidity, i))
                .collect::<Result<Vec<_>, Error>>()?;
            let options = MotionOptions {
                construction: construction.borrow(),
                max_speed_ratio,
            };
            MotionSpline::from_vecs(poses, knots, rule, &options)
        });
        match built {
            Ok(inner) => Ok(Self { inner }),
            Err(e) => Err(to_py(py, &e, "", None)),
        }
    }

    /// The parameters ``t_i`` of the poses, shape ``(N,)`` (as given, or as chosen by the
    /// rule).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let p = self.inner.params().to_vec();
        to_numpy(py, vec![p.len()], p)
    }

    /// The kinematic image the motion was built on: ``"study"``, ``"sphere"`` or
    /// ``"cylinder"``.
    #[getter]
    fn image(&self) -> &'static str {
        image_name(self.inner.image())
    }

    /// The construction: ``"cubic"`` or ``"qb"``.
    #[getter]
    fn method(&self) -> &'static str {
        self.inner.method().name()
    }

    /// The continuity of the motion: ``"C2"`` (cubic), or for Algorithm 1 that of its
    /// default design parameters, ``"C1"`` or ``"GC1"``.
    #[getter]
    fn continuity(&self) -> &'static str {
        match self.inner.options().construction {
            Construction::Cubic(_) => "C2",
            Construction::Qb(o) => continuity_name(o.continuity),
        }
    }

    /// The end conditions ``(start, end)`` of a cubic motion (names, or twists of shape
    /// ``(6,)``); ``None`` for Algorithm 1.
    #[getter]
    fn ends<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyTuple>>> {
        match self.inner.options().construction {
            Construction::Cubic(o) => Ok(Some(PyTuple::new(
                py,
                [end_to_py(py, o.start)?, end_to_py(py, o.end)?],
            )?)),
            Construction::Qb(_) => Ok(None),
        }
    }

    /// ``(t_0, t_n)``: the interval on which the motion is defined.
    #[getter]
    fn parameter_range(&self) -> (f64, f64) {
        self.inner.parameter_range()
    }

    /// The segments (quartic QB-curves, Definition 2), in order.
    #[getter]
    fn segments<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let image = self.inner.image();
        let segs: Vec<PySegment> = self
            .inner
            .segments()
            .iter()
            .enumerate()
            .map(|(index, s)| PySegment {
                inner: *s,
                image,
                index,
            })
            .collect();
        PyTuple::new(py, segs)
    }

    /// The poses ``γ(t)``: a scalar gives ``(4, 4)``, an array of shape ``S`` gives
    /// ``S + (4, 4)``. At a joint the right-hand segment is used.
    ///
    /// Parameters outside ``[t_0, t_n]`` raise ``ParameterError`` naming the index.
    ///
    /// Batches of 65,536 parameters and more are split over the machine's cores (the GIL
    /// released), as are those of ``study``, ``twists`` and ``points``; the numbers are the
    /// same as on one thread.
    ///
    /// ``out``: a C-contiguous, writeable float64 array of the result's shape to write the
    /// result into (and return) instead of a new array, e.g. to reuse one buffer over many
    /// calls; its contents are unspecified if the call raises. The same ``out`` is taken by
    /// ``study`` and ``points``.
    #[pyo3(signature = (t, *, out = None))]
    fn matrices<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let t = read(t, "t")?;
        self.eval().matrices(py, &t, out)
    }

    /// The homogeneous Study points ``c(t)`` of the spline curve (eq. (16); any scale):
    /// ``S + (8,)``.
    #[pyo3(signature = (t, *, out = None))]
    fn study<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let t = read(t, "t")?;
        self.eval().study(py, &t, out)
    }

    /// The twists ``(ω, v)`` from the exact derivative of the curve: ``S + (6,)``.
    ///
    /// ``frame="spatial"``: ``Ṫ T⁻¹ = [[ω^, v], [0, 0]]`` (fixed frame); ``frame="body"``:
    /// ``T⁻¹ Ṫ`` (moving frame).
    #[pyo3(signature = (t, frame = "spatial"))]
    fn twists<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
        frame: &str,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let body = parse_frame(frame)?;
        let t = read(t, "t")?;
        self.eval().twists(py, &t, body)
    }

    /// The paths of body points ``X`` (shape ``(K, 3)`` or ``(3,)``, coordinates in the moving
    /// frame): ``S + (K, 3)``, e.g. ``(M,), (K, 3) -> (M, K, 3)``.
    #[allow(non_snake_case)]
    #[pyo3(signature = (t, X, *, out = None))]
    fn points<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
        X: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let t = read(t, "t")?;
        let x = read(X, "X")?;
        self.eval().points(py, &t, &x, out)
    }

    /// The poses the motion interpolates, shape ``(N, 4, 4)`` (as validated: rotation blocks
    /// projected onto SO(3)).
    #[getter]
    fn poses<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let m: Vec<[[f64; 4]; 4]> = self.inner.poses().iter().map(|d| d.to_matrix()).collect();
        to_numpy(py, vec![m.len(), 4, 4], flat2(m))
    }

    /// The motion's quality as a dict of certified figures: ``speed_ratio`` (the largest speed
    /// times interval length over the chord found at a point: about 1 to 2 when well behaved),
    /// ``worst_parameter`` (that point), ``speed_ratio_upper`` (a certified upper bound: no
    /// point exceeds it; within 1% of ``speed_ratio`` unless the refinement's budget ran out),
    /// ``exceptional_margin`` (the smallest ``|p| / (|p| + |d|)`` found, relative to the
    /// knots: about 1 when well behaved, towards 0 near ``G^u``) and
    /// ``exceptional_margin_lower`` (a certified lower bound of it). ``samples`` evenly spaced
    /// samples per knot interval start the refinement; they change neither the bounds'
    /// validity nor the construction's verdict.
    #[pyo3(signature = (samples = 16))]
    fn quality<'py>(&self, py: Python<'py>, samples: usize) -> PyResult<Bound<'py, PyDict>> {
        let q = py
            .detach(|| self.inner.quality(samples))
            .map_err(|e| to_py(py, &e, "", None))?;
        let d = PyDict::new(py);
        d.set_item("exceptional_margin", q.exceptional_margin)?;
        d.set_item("speed_ratio", q.speed_ratio)?;
        d.set_item("worst_parameter", q.worst_parameter)?;
        d.set_item("speed_ratio_upper", q.speed_ratio_upper)?;
        d.set_item("exceptional_margin_lower", q.exceptional_margin_lower)?;
        Ok(d)
    }

    /// The motion as JSON text in the documented, versioned ``study-motion`` form (version 1,
    /// ``docs/motion-format.md``): poses, parameters, options, image and the segments' Bézier
    /// and control points. Written by the same Rust code as ``study-core``'s ``serde`` feature,
    /// with every number in shortest round-trip form, so that the text reads back bit for bit
    /// in Python and in Rust. ``indent`` (spaces) gives one value per line; ``None`` (the
    /// default) gives one compact line.
    #[pyo3(signature = (*, indent = None))]
    fn to_json(&self, py: Python<'_>, indent: Option<usize>) -> PyResult<String> {
        py.detach(|| write_json(&self.inner, indent))
            .map_err(|e| PyValueError::new_err(format!("cannot write the motion as JSON: {e}")))
    }

    /// The motion saved by ``to_json`` (or by Rust's ``serde_json::to_string``), rebuilt from
    /// its poses, parameters and options and checked against the saved segments bit for bit.
    ///
    /// Raises ``FormatError`` for text that is not JSON, not the ``study-motion`` schema (format
    /// tag, version, fields), or whose segments differ from the rebuilt motion (a tampered or
    /// truncated file); a bad pose or parameter in the file raises the error construction
    /// raises (``PoseError``, ``ParameterError``, ...). Never a different motion.
    #[classmethod]
    fn from_json(_cls: &Bound<'_, pyo3::types::PyType>, py: Python<'_>, s: &str) -> PyResult<Self> {
        let text = s.to_owned();
        match py.detach(|| serde_json::from_str::<MotionForm<f64>>(&text)) {
            Err(e) => Err(format_error(py, &e.to_string())),
            Ok(form) => match py.detach(|| MotionSpline::try_from(form)) {
                Ok(inner) => Ok(Self::from_inner(inner)),
                Err(e) => Err(to_py(py, &e, "", None)),
            },
        }
    }

    /// The JSON form as a dict of plain Python values (lists, floats, strings, ``None``):
    /// ``json.loads(self.to_json())``.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = self.to_json(py, None)?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// The motion of a dict in the JSON form (as ``to_dict`` returns it; JSON values only):
    /// ``from_json(json.dumps(d))``, with the same checks and errors.
    #[classmethod]
    fn from_dict(
        cls: &Bound<'_, pyo3::types::PyType>,
        py: Python<'_>,
        d: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let text: String = py.import("json")?.call_method1("dumps", (d,))?.extract()?;
        Self::from_json(cls, py, &text)
    }

    /// Pickling (also for ``multiprocessing`` and process pools): the compact JSON form,
    /// loaded with ``from_json`` (rebuilt and checked).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let py = slf.py();
        let load = slf.get_type().getattr("from_json")?;
        Ok((load, (slf.get().to_json(py, None)?,)))
    }

    fn __len__(&self) -> usize {
        self.inner.segments().len()
    }

    fn __repr__(&self) -> String {
        let (a, b) = self.inner.parameter_range();
        format!(
            "MotionSpline({} poses, {} segments, method={:?}, image={:?}, continuity={:?}, t in [{a}, {b}])",
            self.inner.params().len(),
            self.inner.segments().len(),
            self.inner.method().name(),
            image_name(self.inner.image()),
            self.continuity(),
        )
    }
}

#[cfg(test)]
mod tests {
    #[test]
    /// The text signature of `MotionSpline` shows `max_speed_ratio=25.0`.
    fn the_signature_shows_the_core_default() {
        assert_eq!(study_core::motion::quality::DEFAULT_MAX_SPEED_RATIO, 25.0);
    }
}
