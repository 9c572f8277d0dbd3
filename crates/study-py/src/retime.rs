//! `retime(motion, ...)` and `RetimedMotion`: a motion run as fast as speed and acceleration
//! limits allow (`study_core::retime`), with a C² piecewise-quintic time law.

use crate::convert::{flat, flat2, read, to_numpy, with_core};
use crate::errors::{format_error, item_error, to_py};
use crate::motion::PyMotionSpline;
use numpy::PyArrayDyn;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use study_core::{
    Boundary, Error, MotionSpline, Reparametrization, RetimeLimits, RetimedSpline, TimeKnot,
};

fn parse_boundary(name: &str, s: &str) -> PyResult<Boundary> {
    match s {
        "rest" => Ok(Boundary::Rest),
        "own-speed" | "own_speed" => Ok(Boundary::OwnSpeed),
        _ => Err(PyValueError::new_err(format!(
            "{name} must be \"rest\" or \"own-speed\", got {s:?}"
        ))),
    }
}

/// A motion retimed to limits: the pose at time ``tau`` is the motion's pose at
/// ``t = s(tau)``, a C2 piecewise-quintic time law (so the retimed motion is again rational).
/// Immutable and safe to share between threads.
#[pyclass(name = "RetimedMotion", module = "study_kinematics", frozen)]
pub struct PyRetimed {
    inner: RetimedSpline<f64>,
    /// The limits it was retimed to (none for a reparametrization), and the limited points.
    limits: [Option<f64>; 4],
    points: Vec<[f64; 3]>,
    /// The deviation from constant speed of a reparametrization.
    deviation: Option<f64>,
    /// Loaded from a saved form (which keeps neither the limits nor the deviation).
    loaded: bool,
}

impl PyRetimed {
    /// Evaluate `f` at every time of `tau` (any shape), `N` numbers each.
    fn each<'py, const N: usize>(
        &self,
        py: Python<'py>,
        tau: &Bound<'py, PyAny>,
        core: &[usize],
        f: impl Fn(&RetimedSpline<f64>, f64) -> Result<[f64; N], Error> + Sync,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let t = read(tau, "tau")?;
        let batch = !t.shape.is_empty();
        let res: Result<Vec<[f64; N]>, (usize, Error)> = py.detach(|| {
            t.data
                .iter()
                .enumerate()
                .map(|(k, x)| f(&self.inner, *x).map_err(|e| (k, e)))
                .collect()
        });
        match res {
            Ok(v) => to_numpy(py, with_core(&t.shape, core), flat(v)),
            Err((k, e)) => Err(item_error(py, &e, "tau", k, batch)),
        }
    }
}

#[pymethods]
impl PyRetimed {
    /// The limits the motion was retimed to: a dict with ``angular_speed``,
    /// ``angular_acceleration``, ``speed``, ``acceleration`` (``None`` where not given) and
    /// ``points`` (``(K, 3)``; empty: the moving frame's origin); ``None`` for a
    /// reparametrization.
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        if self.deviation.is_some() || self.loaded {
            return Ok(None);
        }
        let d = PyDict::new(py);
        for (name, v) in [
            "angular_speed",
            "angular_acceleration",
            "speed",
            "acceleration",
        ]
        .iter()
        .zip(self.limits)
        {
            d.set_item(*name, v)?;
        }
        let pts = flat(self.points.clone());
        d.set_item("points", to_numpy(py, vec![self.points.len(), 3], pts)?)?;
        Ok(Some(d))
    }

    /// The largest deviation from constant speed found (a reparametrization), else ``None``.
    #[getter]
    fn deviation(&self) -> Option<f64> {
        self.deviation
    }

    /// The duration: the time range is ``[0, duration]``.
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }

    /// The times at which the motion passes its poses (the knots ``t_i``), shape ``(n,)``.
    #[getter]
    fn knot_times<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let params = self.inner.motion().params();
        let v: Result<Vec<f64>, Error> = params.iter().map(|t| self.inner.time_of(*t)).collect();
        let v = v.map_err(|e| to_py(py, &e, "", None))?;
        to_numpy(py, vec![v.len()], v)
    }

    /// The time law's nodes ``(tau_k, t_k, ds/dtau, d2s/dtau2)``, shape ``(m, 4)``.
    #[getter]
    fn nodes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let v: Vec<[f64; 4]> = self
            .inner
            .knots()
            .iter()
            .map(|k: &TimeKnot<f64>| [k.time(), k.parameter(), k.rate(), k.acceleration()])
            .collect();
        to_numpy(py, vec![v.len(), 4], flat(v))
    }

    /// The time law at the times ``tau``: ``S + (3,)`` with ``(t, ds/dtau, d2s/dtau2)``.
    fn time_law<'py>(
        &self,
        py: Python<'py>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.each::<3>(py, tau, &[3], |r, x| r.time_law(x))
    }

    /// The poses at the times ``tau`` as ``S + (4, 4)`` matrices.
    fn matrices<'py>(
        &self,
        py: Python<'py>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let t = read(tau, "tau")?;
        let batch = !t.shape.is_empty();
        let res: Result<Vec<[[f64; 4]; 4]>, (usize, Error)> = py.detach(|| {
            t.data
                .iter()
                .enumerate()
                .map(|(k, x)| self.inner.matrix(*x).map_err(|e| (k, e)))
                .collect()
        });
        match res {
            Ok(v) => to_numpy(py, with_core(&t.shape, &[4, 4]), flat2(v)),
            Err((k, e)) => Err(item_error(py, &e, "tau", k, batch)),
        }
    }

    /// The twists ``(omega, v)`` at the times ``tau``: ``S + (6,)``; ``frame`` is
    /// ``"spatial"`` (default) or ``"body"``.
    #[pyo3(signature = (tau, frame = "spatial"))]
    fn twists<'py>(
        &self,
        py: Python<'py>,
        tau: &Bound<'py, PyAny>,
        frame: &str,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let body = match frame {
            "spatial" => false,
            "body" => true,
            _ => {
                return Err(PyValueError::new_err(format!(
                    "frame must be \"spatial\" or \"body\", got {frame:?}"
                )));
            }
        };
        self.each::<6>(py, tau, &[6], move |r, x| {
            if body { r.body_twist(x) } else { r.twist(x) }.map(|t| t.to_array())
        })
    }

    /// Velocities and accelerations at the times ``tau`` (fixed frame), of the body and of the
    /// body point ``point`` (default: the moving frame's origin): a dict of ``S + (3,)`` arrays
    /// ``angular_velocity``, ``angular_acceleration``, ``velocity``, ``acceleration``.
    #[pyo3(signature = (tau, point = None))]
    fn kinematics<'py>(
        &self,
        py: Python<'py>,
        tau: &Bound<'py, PyAny>,
        point: Option<[f64; 3]>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let x = point.unwrap_or([0.0; 3]);
        if x.iter().any(|v| !v.is_finite()) {
            return Err(PyValueError::new_err("point must be finite"));
        }
        let t = read(tau, "tau")?;
        let batch = !t.shape.is_empty();
        let res: Result<Vec<_>, (usize, Error)> = py.detach(|| {
            t.data
                .iter()
                .enumerate()
                .map(|(k, v)| self.inner.kinematics(*v, x).map_err(|e| (k, e)))
                .collect()
        });
        let ks = res.map_err(|(k, e)| item_error(py, &e, "tau", k, batch))?;
        let d = PyDict::new(py);
        let shape = with_core(&t.shape, &[3]);
        let part = |f: fn(&study_core::Kinematics<f64>) -> [f64; 3]| -> Vec<f64> {
            flat(ks.iter().map(f).collect())
        };
        d.set_item(
            "angular_velocity",
            to_numpy(py, shape.clone(), part(|k| k.angular_velocity))?,
        )?;
        d.set_item(
            "angular_acceleration",
            to_numpy(py, shape.clone(), part(|k| k.angular_acceleration))?,
        )?;
        d.set_item(
            "velocity",
            to_numpy(py, shape.clone(), part(|k| k.velocity))?,
        )?;
        d.set_item(
            "acceleration",
            to_numpy(py, shape, part(|k| k.acceleration))?,
        )?;
        Ok(d)
    }

    /// The exact rational form of the retimed motion on cell ``cell`` (between the time law's
    /// nodes ``cell`` and ``cell + 1``, see ``nodes``): the ``(21, 8)`` homogeneous Bézier
    /// control points, in the cell's local time ``(tau - tau_k) / (tau_k+1 - tau_k)``, of the
    /// motion's Study curve composed with the quintic time law (degree 20).
    fn cell_bezier<'py>(
        &self,
        py: Python<'py>,
        cell: usize,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let b = self
            .inner
            .cell_bezier(cell)
            .map_err(|e| to_py(py, &e, "", None))?;
        to_numpy(py, vec![21, 8], flat(b.to_vec()))
    }

    /// Certified upper bounds, over the whole of cell ``cell`` (between the time law's nodes
    /// ``cell`` and ``cell + 1``), of the ratios to their limits of the angular speed, the
    /// angular acceleration, and the speed and acceleration of the limited points: shape
    /// ``(4,)``, 0 for a limit not given, ``inf`` where none could be proved. The certificate
    /// ``retime`` accepts every cell by (at most ``1 - 2**-12`` there). The limits (and
    /// ``points``, as in ``retime``) default to those the motion was retimed to; give them for
    /// a reparametrized or loaded motion, or to audit against other limits.
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (cell, *, angular_speed = None, angular_acceleration = None, speed = None, acceleration = None, points = None))]
    fn certified_ratios<'py>(
        &self,
        py: Python<'py>,
        cell: usize,
        angular_speed: Option<f64>,
        angular_acceleration: Option<f64>,
        speed: Option<f64>,
        acceleration: Option<f64>,
        points: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let given = [angular_speed, angular_acceleration, speed, acceleration];
        let (given, pts) =
            if given.iter().all(Option::is_none) && points.is_none_or(|p| p.is_none()) {
                (self.limits, self.points.clone())
            } else {
                (given, read_points(points)?)
            };
        let limits = RetimeLimits {
            angular_speed: positive("angular_speed", given[0])?,
            angular_acceleration: positive("angular_acceleration", given[1])?,
            speed: positive("speed", given[2])?,
            acceleration: positive("acceleration", given[3])?,
            points: &pts,
            ..RetimeLimits::default()
        };
        let r = py
            .detach(|| self.inner.certified_ratios(&limits, cell))
            .map_err(|e| to_py(py, &e, "", None))?;
        to_numpy(py, vec![4], r.to_vec())
    }

    /// The retimed motion as JSON: the motion's saved form (``MotionSpline.to_json``) and the
    /// time law's nodes. The limits are not saved.
    #[pyo3(signature = (indent = None))]
    fn to_json(&self, py: Python<'_>, indent: Option<usize>) -> PyResult<String> {
        py.detach(|| match indent {
            None => serde_json::to_string(&self.inner),
            Some(n) => {
                let pad = vec![b' '; n];
                let fmt = serde_json::ser::PrettyFormatter::with_indent(&pad);
                let mut out = Vec::new();
                let mut ser = serde_json::Serializer::with_formatter(&mut out, fmt);
                serde::Serialize::serialize(&self.inner, &mut ser)
                    .map(|()| String::from_utf8(out).unwrap_or_default())
            }
        })
        .map_err(|e| PyValueError::new_err(format!("cannot write the retimed motion as JSON: {e}")))
    }

    /// A retimed motion saved by ``to_json``: the motion rebuilt and checked, the time law
    /// checked against it. Raises ``FormatError`` for anything else.
    #[staticmethod]
    fn from_json(py: Python<'_>, s: &str) -> PyResult<Self> {
        let text = s.to_owned();
        match py.detach(|| serde_json::from_str::<RetimedSpline<f64>>(&text)) {
            Ok(inner) => Ok(Self {
                inner,
                limits: [None; 4],
                points: Vec::new(),
                deviation: None,
                loaded: true,
            }),
            Err(e) => Err(format_error(py, &e.to_string())),
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "RetimedMotion(duration={}, poses={}, nodes={})",
            self.inner.duration(),
            self.inner.motion().params().len(),
            self.inner.knots().len()
        )
    }
}

/// The limited body points: ``(3,)`` or ``(K, 3)``, none for the moving frame's origin.
fn read_points(points: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<[f64; 3]>> {
    match points {
        Some(p) if !p.is_none() => {
            let input = read(p, "points")?;
            let ok = matches!(input.shape.as_slice(), [3] | [_, 3]);
            if !ok {
                return Err(PyValueError::new_err(format!(
                    "points must have shape (3,) or (K, 3), got {:?}",
                    input.shape
                )));
            }
            Ok(input
                .data
                .chunks_exact(3)
                .map(|c| [c[0], c[1], c[2]])
                .collect())
        }
        _ => Ok(Vec::new()),
    }
}

fn positive(name: &str, v: Option<f64>) -> PyResult<Option<f64>> {
    match v {
        Some(x) if !(x.is_finite() && x > 0.0) => Err(PyValueError::new_err(format!(
            "{name} must be a positive finite number, got {x}"
        ))),
        _ => Ok(v),
    }
}

/// Retime ``motion`` (a ``MotionSpline``) to run as fast as the limits allow: the
/// time-optimal profile along the path (phase plane: largest path speed from the velocity
/// limits, then TOPP-RA's backward and forward passes under the acceleration limits),
/// represented by a C2 piecewise-quintic time law certified against the limits on every cell
/// (upper bounds over the whole cell, not samples; computed on all cores, the GIL released). Limits (any of them, at least one): ``angular_speed``,
/// ``angular_acceleration`` of the body, ``speed``, ``acceleration`` of each of ``points``
/// (``(K, 3)`` body points, default the moving frame's origin); ``start``/``end``: ``"rest"``
/// (default) or ``"own-speed"``; ``cells_per_piece``: cells of the time law in every Bézier
/// piece (0, the default: automatic, at least 1 a piece (8 for Algorithm 1) and 1,024 in all, at
/// most 32 a piece).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (motion, *, angular_speed = None, angular_acceleration = None, speed = None, acceleration = None, points = None, start = "rest", end = "rest", cells_per_piece = 0))]
pub fn retime(
    py: Python<'_>,
    motion: &PyMotionSpline,
    angular_speed: Option<f64>,
    angular_acceleration: Option<f64>,
    speed: Option<f64>,
    acceleration: Option<f64>,
    points: Option<&Bound<'_, PyAny>>,
    start: &str,
    end: &str,
    cells_per_piece: usize,
) -> PyResult<PyRetimed> {
    let pts = read_points(points)?;
    let limits = RetimeLimits {
        angular_speed: positive("angular_speed", angular_speed)?,
        angular_acceleration: positive("angular_acceleration", angular_acceleration)?,
        speed: positive("speed", speed)?,
        acceleration: positive("acceleration", acceleration)?,
        points: &pts,
        start: parse_boundary("start", start)?,
        end: parse_boundary("end", end)?,
        cells_per_piece,
    };
    let m: &MotionSpline<f64> = motion.core();
    let res = py.detach(|| m.retime(&limits));
    let given = [
        limits.angular_speed,
        limits.angular_acceleration,
        limits.speed,
        limits.acceleration,
    ];
    res.map(|inner| PyRetimed {
        inner,
        limits: given,
        points: pts.clone(),
        deviation: None,
        loaded: false,
    })
    .map_err(|e| to_py(py, &e, "", None))
}

/// ``motion`` at constant speed: ``kind="arc-length"`` (the speed of the body point ``point``,
/// default the moving frame's origin, is 1: the time is its arc length) or ``kind="angle"``
/// (the angular speed is 1), to ``tolerance`` (the largest deviation found on every cell, in
/// ``deviation``). The same C2 piecewise-quintic time law as ``retime``.
#[pyfunction]
#[pyo3(signature = (motion, kind = "arc-length", *, point = None, tolerance = 1e-6))]
pub fn reparametrize(
    py: Python<'_>,
    motion: &PyMotionSpline,
    kind: &str,
    point: Option<[f64; 3]>,
    tolerance: f64,
) -> PyResult<PyRetimed> {
    let kind = match kind {
        "arc-length" | "arc_length" => Reparametrization::ArcLength(point.unwrap_or([0.0; 3])),
        "angle" => Reparametrization::Angle,
        _ => {
            return Err(PyValueError::new_err(format!(
                "kind must be \"arc-length\" or \"angle\", got {kind:?}"
            )));
        }
    };
    let m: &MotionSpline<f64> = motion.core();
    let res = py.detach(|| m.reparametrize(kind, tolerance));
    res.map(|(inner, dev)| PyRetimed {
        inner,
        limits: [None; 4],
        points: Vec::new(),
        deviation: Some(dev),
        loaded: false,
    })
    .map_err(|e| to_py(py, &e, "", None))
}
