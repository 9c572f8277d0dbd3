//! Evaluation of any motion or segment on numpy arrays: batches on all cores with the GIL
//! released, results written in place, the failing item located.

use crate::convert::{Input, chunks_mut, filled, flat, items, to_numpy, with_core, write_result};
use crate::errors::{item_error, to_py};
use numpy::PyArrayDyn;
use pyo3::prelude::*;
use study_core::{Error, MotionCurve, Twist, batch_on_threads, matrices_into_threads};

/// Where the first failing parameter of a batch is: `probe` is the single-item evaluation.
pub(crate) fn locate(
    ts: &[f64],
    probe: impl Fn(f64) -> Result<(), Error>,
) -> Option<(usize, Error)> {
    ts.iter()
        .enumerate()
        .find_map(|(k, t)| probe(*t).err().map(|e| (k, e)))
}

/// Batch evaluation shared by `MotionSpline` and `Segment`: everything runs without the GIL.
pub(crate) struct Eval<'a, M> {
    pub(crate) curve: &'a M,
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

    pub(crate) fn matrices<'py>(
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

    pub(crate) fn study<'py>(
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

    pub(crate) fn twists<'py>(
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

    pub(crate) fn points<'py>(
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
