//! `MotionSpline` and `Segment`: the spline motion of section 4 (Algorithm 1) as frozen
//! Python classes, safe to share between threads.

use crate::convert::{
    Input, chunks_mut, filled, flat, flat2, items, matrix, read, read_optional, shape_text,
    to_numpy, with_core, write_result,
};
use crate::errors::{format_error, item_error, to_py};
use crate::functions::{displacements, rigidity_tolerance};
use numpy::PyArrayDyn;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyTuple};
use study_core::features::serde_forms::MotionForm;
use study_core::motion::quality::DEFAULT_MAX_SPEED_RATIO;
use study_core::{
    Construction, Continuity, CubicOptions, Displacement, End, Error, ImageChoice, ImageKind,
    Method, Motion, MotionCurve, MotionOptions, MotionSpline, OwnedConstruction, ParameterRule,
    QbOptions, Segment, Twist, batch_on_threads, matrices_into_threads,
};

fn image_name(kind: ImageKind) -> &'static str {
    match kind {
        ImageKind::Sphere => "sphere",
        ImageKind::Cylinder => "cylinder",
        _ => "study",
    }
}

fn continuity_name(c: Continuity) -> &'static str {
    match c {
        Continuity::Gc1 => "GC1",
        _ => "C1",
    }
}

fn parse_continuity(s: &str) -> PyResult<Continuity> {
    match s.to_ascii_uppercase().as_str() {
        "C1" => Ok(Continuity::C1),
        "GC1" => Ok(Continuity::Gc1),
        _ => Err(PyValueError::new_err(format!(
            "continuity must be \"C1\" or \"GC1\", got {s:?}"
        ))),
    }
}

fn parse_image(s: &str) -> PyResult<ImageChoice> {
    match s.to_ascii_lowercase().as_str() {
        "auto" => Ok(ImageChoice::Auto),
        "study" => Ok(ImageChoice::Study),
        "sphere" => Ok(ImageChoice::Sphere),
        "cylinder" => Ok(ImageChoice::Cylinder),
        _ => Err(PyValueError::new_err(format!(
            "image must be \"auto\", \"study\", \"sphere\" or \"cylinder\", got {s:?}"
        ))),
    }
}

fn parse_frame(s: &str) -> PyResult<bool> {
    match s {
        "spatial" => Ok(false),
        "body" => Ok(true),
        _ => Err(PyValueError::new_err(format!(
            "frame must be \"spatial\" or \"body\", got {s:?}"
        ))),
    }
}

fn positive_tolerance(name: &str, v: Option<f64>, default: f64) -> PyResult<f64> {
    match v {
        None => Ok(default),
        Some(t) if t >= 0.0 && t.is_finite() => Ok(t),
        Some(t) => Err(PyValueError::new_err(format!(
            "{name} must be a finite number >= 0, got {t}"
        ))),
    }
}

/// Where the first failing parameter of a batch is: `probe` is the single-item evaluation.
fn locate(ts: &[f64], probe: impl Fn(f64) -> Result<(), Error>) -> Option<(usize, Error)> {
    ts.iter()
        .enumerate()
        .find_map(|(k, t)| probe(*t).err().map(|e| (k, e)))
}

/// Batch evaluation shared by `MotionSpline` and `Segment`: everything runs without the GIL.
struct Eval<'a, M> {
    curve: &'a M,
}

impl<M: MotionCurve<f64> + Sync> Eval<'_, M> {
    fn fail(
        &self,
        py: Python<'_>,
        t: &Input,
        e: Error,
        probe: impl Fn(f64) -> Result<(), Error>,
    ) -> PyErr {
        let batch = !t.shape.is_empty();
        match locate(&t.data, probe) {
            Some((k, e)) => item_error(py, &e, "t", k, batch),
            None => to_py(py, &e, "", None),
        }
    }

    // matrices, study and points write into the storage of the array they return
    // (`convert::write_result`), without the GIL.

    fn matrices<'py>(
        &self,
        py: Python<'py>,
        t: &Input,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let ts = &t.data;
        let res = write_result(py, &with_core(&t.shape, &[4, 4]), out, |out| {
            let out = chunks_mut::<_, 4>(chunks_mut::<_, 4>(out));
            // Long batches on every core (the same results and errors).
            matrices_into_threads(self.curve, ts, out, 0)
        })?;
        res.map_err(|e| self.fail(py, t, e, |x| self.curve.matrix(x).map(|_| ())))
    }

    fn study<'py>(
        &self,
        py: Python<'py>,
        t: &Input,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let ts = &t.data;
        let res = write_result(py, &with_core(&t.shape, &[8]), out, |out| {
            batch_on_threads(ts, chunks_mut::<_, 8>(out), 1, 0, |t, o| {
                self.curve.study_into(t, o)
            })
        })?;
        res.map_err(|e| self.fail(py, t, e, |x| self.curve.study(x).map(|_| ())))
    }

    fn twists<'py>(
        &self,
        py: Python<'py>,
        t: &Input,
        body: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let ts = &t.data;
        let mut out = filled(Twist::default(), ts.len())?;
        let res = py.detach(|| {
            batch_on_threads(ts, &mut out, 1, 0, |t, o| {
                self.curve.twists_into(t, body, o)
            })
            .map(|()| out.iter().map(Twist::to_array).collect::<Vec<_>>())
        });
        match res {
            Ok(v) => to_numpy(py, with_core(&t.shape, &[6]), flat(v)),
            Err(e) => Err(self.fail(py, t, e, |x| {
                if body {
                    self.curve.body_twist(x).map(|_| ())
                } else {
                    self.curve.twist(x).map(|_| ())
                }
            })),
        }
    }

    fn points<'py>(
        &self,
        py: Python<'py>,
        t: &Input,
        x: &Input,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let lead = crate::convert::leading_shape(x, "X", &[3])?;
        let xs = items::<3>(&x.data);
        let ts = &t.data;
        let mut shape = t.shape.clone();
        shape.extend_from_slice(&lead);
        let res = write_result(py, &with_core(&shape, &[3]), out, |out| {
            batch_on_threads(ts, chunks_mut::<_, 3>(out), xs.len(), 0, |t, o| {
                self.curve.points_into(t, xs, o)
            })
        })?;
        res.map_err(|e| self.fail(py, t, e, |s| self.curve.matrix(s).map(|_| ())))
    }
}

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

fn parse_method(s: &str) -> PyResult<Method> {
    match s.to_ascii_lowercase().as_str() {
        "cubic" => Ok(Method::Cubic),
        "qb" => Ok(Method::Qb),
        _ => Err(PyValueError::new_err(format!(
            "method must be \"cubic\" or \"qb\", got {s:?}"
        ))),
    }
}

/// One end condition: a name or a spatial twist of six numbers.
fn parse_end(e: &Bound<'_, PyAny>) -> PyResult<End<f64>> {
    if e.is_instance_of::<PyString>() {
        let s: String = e.extract()?;
        return match s.to_ascii_lowercase().as_str() {
            "not-a-knot" => Ok(End::NotAKnot),
            "natural" => Ok(End::Natural),
            "rest" => Ok(End::Rest),
            "periodic" => Ok(End::Periodic),
            _ => Err(PyValueError::new_err(format!(
                "an end condition must be \"not-a-knot\", \"natural\", \"rest\", \"periodic\" or a twist of shape (6,), got {s:?}"
            ))),
        };
    }
    let t = read(e, "ends")?;
    if t.shape != [6] || !t.data.iter().all(|v| v.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "a twist end condition must be 6 finite numbers (wx, wy, wz, vx, vy, vz), got shape {}",
            shape_text(&t.shape)
        )));
    }
    let d = &t.data;
    Ok(End::Twist(Twist {
        angular: [d[0], d[1], d[2]],
        linear: [d[3], d[4], d[5]],
    }))
}

/// `ends`: one condition for both ends, or a pair `(start, end)`.
fn parse_ends(e: &Bound<'_, PyAny>) -> PyResult<CubicOptions<f64>> {
    if e.is_instance_of::<PyString>() {
        return Ok(CubicOptions::with_ends(parse_end(e)?));
    }
    if let Ok(pair) = e.extract::<(Bound<'_, PyAny>, Bound<'_, PyAny>)>() {
        let (a, b) = (parse_end(&pair.0)?, parse_end(&pair.1)?);
        return Ok(CubicOptions {
            start: a,
            end: b,
            ..CubicOptions::default()
        });
    }
    Err(PyValueError::new_err(
        "ends must be an end condition or a pair (start, end) of them",
    ))
}

fn end_to_py<'py>(py: Python<'py>, e: End<f64>) -> PyResult<Bound<'py, PyAny>> {
    Ok(match e {
        End::NotAKnot => PyString::new(py, "not-a-knot").into_any(),
        End::Natural => PyString::new(py, "natural").into_any(),
        End::Rest => PyString::new(py, "rest").into_any(),
        End::Periodic => PyString::new(py, "periodic").into_any(),
        End::Twist(t) => to_numpy(py, vec![6], t.to_array().to_vec())?.into_any(),
    })
}

/// `params` as given: an array, `None`, `"uniform"` or `"chord"`.
fn parameter_rule(
    params: Option<&Bound<'_, PyAny>>,
    length_scale: f64,
) -> PyResult<(ParameterRule<f64>, Option<Vec<f64>>)> {
    Ok(match params {
        None => (ParameterRule::Uniform, None),
        Some(p) if p.is_none() => (ParameterRule::Uniform, None),
        Some(p) if p.is_instance_of::<PyString>() => {
            let s: String = p.extract()?;
            match s.as_str() {
                "uniform" => (ParameterRule::Uniform, None),
                "chord" => {
                    if !(length_scale > 0.0 && length_scale.is_finite()) {
                        return Err(PyValueError::new_err(format!(
                            "length_scale must be a finite number > 0, got {length_scale}"
                        )));
                    }
                    (ParameterRule::ChordLength { length_scale }, None)
                }
                _ => {
                    return Err(PyValueError::new_err(format!(
                        "params must be an array of shape (N,), None, \"uniform\" or \"chord\", got {s:?}"
                    )));
                }
            }
        }
        Some(p) => {
            let t = read(p, "params")?;
            if t.shape.len() != 1 {
                return Err(PyValueError::new_err(format!(
                    "expected params of shape (N,), got {}",
                    shape_text(&t.shape)
                )));
            }
            (ParameterRule::Uniform, Some(t.data))
        }
    })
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
            MotionSpline::with_rule(&poses, knots.as_deref(), rule, &options)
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

/// One segment of a ``MotionSpline``, in Study coordinates: for ``method="cubic"`` the cubic
/// over ``[t_i, t_{i+1}]``, for ``method="qb"`` the quartic QB-curve ``C_i`` over
/// ``[t_{2i}, t_{2i+2}]`` (Definition 2).
///
/// Its evaluation methods use this segment alone, also at its end, where the spline itself
/// switches to the next segment: comparing two neighbours there checks the continuity at a
/// joint.
#[pyclass(name = "Segment", module = "study_kinematics", frozen)]
pub struct PySegment {
    inner: Segment<f64>,
    image: ImageKind,
    index: usize,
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

#[cfg(test)]
mod tests {
    #[test]
    /// The text signature of `MotionSpline` shows `max_speed_ratio=25.0`.
    fn the_signature_shows_the_core_default() {
        assert_eq!(study_core::motion::quality::DEFAULT_MAX_SPEED_RATIO, 25.0);
    }
}
