//! Decoding of fuzz inputs and the checks run on them.
//!
//! One file, two users: the cargo-fuzz targets in `fuzz/fuzz_targets/` include it with
//! `#[path]`, and `tests/fuzz_regressions.rs` replays every file of `fuzz/regressions/` through
//! the same functions. It depends on `study-core` only (no fuzzing crate), so the regression
//! test stays an ordinary integration test.
//!
//! Each `check_*` function takes raw bytes and returns the *findings*: a panic of the library
//! is a crash (it propagates), a finding is a lie (an `Ok` result that is wrong, or a valid
//! input that is rejected). The fuzz targets panic on any finding.
//!
//! The files in `fuzz/regressions/` mean what this decoding makes of them: change the decoding
//! of a target and its regression files test something else (the named tests in
//! `fuzz_regressions.rs` write each bug's input out and do not depend on the decoding).
//! `FUZZ_DUMP=1` prints a decoded spline input.

use study_core::{
    Biquaternion, Construction, Continuity, Displacement, FrameChange, ImageChoice, MotionCurve,
    MotionOptions, MotionSpline, ParameterRule, QbOptions, Real, Segment, algebra::study,
    build_motion_into, construct::algorithm1::default_condition_tolerance,
    default_rigidity_tolerance,
};

/// What the checks found: empty when all is well.
pub type Findings = Vec<String>;

/// How often the deeper checks ran (for judging a corpus; not used by the checks).
pub mod stats {
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// Spline inputs decoded.
    pub static SPLINE_INPUTS: AtomicUsize = AtomicUsize::new(0);
    /// Motions built (`MotionSpline::new` Ok).
    pub static SPLINE_BUILT: AtomicUsize = AtomicUsize::new(0);
    /// Motions whose interpolation was checked (well-scaled data).
    pub static SPLINE_INTERPOLATION_CHECKED: AtomicUsize = AtomicUsize::new(0);
    /// Poses checked for interpolation.
    pub static POSES_CHECKED: AtomicUsize = AtomicUsize::new(0);

    /// How often each error of `MotionSpline::new` occurred (by variant name).
    pub static SPLINE_ERRORS: std::sync::Mutex<std::collections::BTreeMap<String, usize>> =
        std::sync::Mutex::new(std::collections::BTreeMap::new());

    pub(crate) fn error(e: &study_core::Error) {
        let name = format!("{e:?}");
        let name = if std::env::var_os("FUZZ_STATS_FULL").is_some() {
            name
        } else {
            name.split([' ', '{', '(']).next().unwrap_or("").to_string()
        };
        if let Ok(mut m) = SPLINE_ERRORS.lock() {
            *m.entry(name).or_default() += 1;
        }
    }

    pub(crate) fn bump(c: &AtomicUsize, by: usize) {
        c.fetch_add(by, Ordering::Relaxed);
    }
}

// ---------------------------------------------------------------------------------------
// Decoding
// ---------------------------------------------------------------------------------------

/// A reader of fuzz bytes; past the end it yields zeros, so every input decodes.
pub struct Bytes<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Bytes<'a> {
    /// Read `data` from its start.
    pub fn new(data: &'a [u8]) -> Self {
        Self { data, pos: 0 }
    }

    /// The next byte (0 past the end).
    pub fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos = self.pos.saturating_add(1);
        b
    }

    fn array<const N: usize>(&mut self) -> [u8; N] {
        core::array::from_fn(|_| self.u8())
    }

    /// A small signed integer.
    pub fn i8(&mut self) -> i8 {
        self.u8() as i8
    }

    /// A well-scaled finite value in about `[-8, 8]`, multiples of `1/4096`.
    pub fn nice(&mut self) -> f64 {
        f64::from(i16::from_le_bytes(self.array())) / 4096.0
    }

    /// A fraction strictly inside `(0, 1)`.
    pub fn fraction(&mut self) -> f64 {
        (f64::from(self.u8()) + 0.5) / 256.0
    }

    /// Any `f64`, with the hostile ones frequent: NaN (both signs), infinities, signed
    /// zeros, subnormals, the extremes, values next to 1 and to π, huge and tiny values,
    /// raw bit patterns, and well-scaled values.
    pub fn f64(&mut self) -> f64 {
        let tag = self.u8();
        match tag {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => 0.0,
            4 => -0.0,
            5 => 1.0,
            6 => -1.0,
            7 => f64::from_bits(1),
            8 => -f64::MIN_POSITIVE / 3.0,
            9 => f64::MAX,
            10 => -f64::MAX,
            11 => 1e-300 * f64::from(self.i8()),
            12 => 1e300 * f64::from(self.i8()),
            13 => 1.0 + f64::EPSILON * f64::from(self.i8()),
            14 => core::f64::consts::PI - 1e-10 * f64::from(self.u8()),
            15 => -f64::NAN,
            16 => 1e6 * f64::from(self.i8()),
            17 => 1e-6 * f64::from(self.i8()),
            18 => f64::MIN_POSITIVE * f64::from(self.i8()),
            19..=40 => f64::from_le_bytes(self.array()),
            _ => f64::from(i16::from_le_bytes(self.array())) / 256.0,
        }
    }

    /// Any `f32`, hostile ones frequent (as [`Bytes::f64`]).
    pub fn f32(&mut self) -> f32 {
        let tag = self.u8();
        match tag {
            0 => f32::NAN,
            1 => f32::INFINITY,
            2 => f32::NEG_INFINITY,
            3 => 0.0,
            4 => -0.0,
            5 => 1.0,
            6 => f32::from_bits(1),
            7 => f32::MAX,
            8 => -f32::MAX,
            9 => 1.0 + f32::EPSILON * f32::from(self.i8()),
            10 => f32::MIN_POSITIVE * f32::from(self.i8()),
            11 => 1e30 * f32::from(self.i8()),
            12..=40 => f32::from_le_bytes(self.array()),
            _ => f32::from(i16::from_le_bytes(self.array())) / 256.0,
        }
    }

    /// A tolerance: the given default, a well-scaled one, or anything.
    pub fn tolerance(&mut self, default: f64) -> f64 {
        match self.u8() % 4 {
            0 | 1 => default,
            2 => 10f64.powi(-i32::from(self.u8() % 16)),
            _ => self.f64(),
        }
    }

    /// A rigid displacement: rotation about a well-scaled axis (sometimes by π, by nearly π,
    /// by nearly 0), translation well-scaled, huge (1e6), tiny or zero.
    pub fn rigid(&mut self) -> Displacement<f64> {
        let axis = [self.nice(), self.nice(), self.nice()];
        let angle = match self.u8() % 8 {
            0 => core::f64::consts::PI,
            1 => core::f64::consts::PI - 1e-9 * self.fraction(),
            2 => 1e-9 * self.nice(),
            3 => 0.0,
            _ => self.nice(),
        };
        let scale = match self.u8() % 8 {
            0 => 1e6,
            1 => 1e-6,
            2 => 0.0,
            _ => 1.0,
        };
        let p = [
            self.nice() * scale,
            self.nice() * scale,
            self.nice() * scale,
        ];
        Displacement::from_axis_angle(axis, angle, p)
            .unwrap_or_else(|_| Displacement::from_translation(p))
    }

    /// A 4x4 matrix, often a pose, often not: raw, a pose with one entry replaced, a pose
    /// with a scaled or sheared rotation block, a mirrored pose, or an exact pose.
    pub fn matrix(&mut self) -> [[f64; 4]; 4] {
        match self.u8() % 10 {
            0 => core::array::from_fn(|_| core::array::from_fn(|_| self.f64())),
            1 => {
                let mut m = self.rigid().to_matrix();
                let k = usize::from(self.u8() % 16);
                m[k / 4][k % 4] = self.f64();
                m
            }
            2 => {
                let mut m = self.rigid().to_matrix();
                let f = 1.0 + self.nice() * 10f64.powi(-i32::from(self.u8() % 14));
                let (i, j) = (usize::from(self.u8() % 3), usize::from(self.u8() % 3));
                if self.bool() {
                    m[i][j] *= f; // one entry scaled
                } else {
                    for row in m.iter_mut().take(3) {
                        row[j] *= f; // one column scaled
                    }
                    m[i][(j + 1) % 3] += f - 1.0; // and a shear
                }
                m
            }
            3 => {
                let mut m = self.rigid().to_matrix();
                let j = usize::from(self.u8() % 3);
                for row in m.iter_mut().take(3) {
                    row[j] = -row[j];
                }
                m
            }
            4 => {
                // The whole rotation block scaled by anything (huge, tiny, zero, NaN, ...).
                let mut m = self.rigid().to_matrix();
                let f = self.f64();
                for row in m.iter_mut().take(3) {
                    for v in row.iter_mut().take(3) {
                        *v *= f;
                    }
                }
                m
            }
            _ => self.rigid().to_matrix(),
        }
    }

    /// A boolean.
    pub fn bool(&mut self) -> bool {
        self.u8() & 1 == 1
    }
}

// ---------------------------------------------------------------------------------------
// Shared checks
// ---------------------------------------------------------------------------------------

/// Errors compared by their text (a NaN in an error is equal to itself here).
fn same_error(e: &study_core::Error, f: &study_core::Error) -> bool {
    format!("{e:?}") == format!("{f:?}")
}

fn max_abs(v: impl IntoIterator<Item = f64>) -> f64 {
    v.into_iter().fold(0.0, |m, x| {
        if x.abs() > m || x.is_nan() {
            x.abs()
        } else {
            m
        }
    })
}

/// `max |Rᵀ R - E|` and `det R` of a 3x3 block (computed in f64).
fn rigidity(r: &[[f64; 3]; 3]) -> (f64, f64) {
    let mut dev = 0.0f64;
    for i in 0..3 {
        for j in 0..3 {
            let s = r[0][i] * r[0][j] + r[1][i] * r[1][j] + r[2][i] * r[2][j];
            let e = if i == j { 1.0 } else { 0.0 };
            let d = (s - e).abs();
            if d.is_nan() || d > dev {
                dev = d; // NaN sticks
            }
        }
    }
    let det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
        - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
        + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
    (dev, det)
}

fn block<T: Real>(m: &[[T; 4]; 4]) -> [[f64; 3]; 3] {
    core::array::from_fn(|i| core::array::from_fn(|j| m[i][j].to_f64()))
}

/// A finding unless `m` is a finite rigid pose matrix within `tol`.
fn check_pose_matrix<T: Real>(m: &[[T; 4]; 4], tol: f64, what: &str, out: &mut Findings) {
    let finite = m.iter().flatten().all(|v| v.is_finite());
    let (dev, det) = rigidity(&block(m));
    let last = [m[3][0], m[3][1], m[3][2], m[3][3]].map(Real::to_f64);
    if !finite || !(dev <= tol) || !((det - 1.0).abs() <= tol) || last != [0.0, 0.0, 0.0, 1.0] {
        out.push(format!(
            "{what}: Ok but not a finite rigid pose (|RᵀR-E| = {dev:e}, det = {det}): {m:?}"
        ));
    }
}

fn check_displacement<T: Real>(d: &Displacement<T>, tol: f64, what: &str, out: &mut Findings) {
    check_pose_matrix(&d.to_matrix(), tol, what, out);
}

fn to64<T: Real, const N: usize>(a: [T; N]) -> [f64; N] {
    a.map(Real::to_f64)
}

// ---------------------------------------------------------------------------------------
// Target `pose_validation`
// ---------------------------------------------------------------------------------------

/// `Displacement::from_matrix` and `from_matrix_with_tolerance` (f64 and f32) on one matrix.
///
/// Findings: an `Ok` that is not rigid (`|RᵀR - E| <= 1e-9`, `det = 1` within 1e-9; 1e-5 in
/// f32), that moved the translation or moved the rotation further than the input's own
/// deviation from orthonormality allows, or that `from_matrix` would not accept again; an
/// exactly rigid input rejected; an error that names the wrong defect.
pub fn check_pose_validation(data: &[u8]) -> Findings {
    let mut b = Bytes::new(data);
    let mut out = Findings::new();
    let exact = b.u8().is_multiple_of(4);
    let m = if exact {
        b.rigid().to_matrix()
    } else {
        b.matrix()
    };
    let tol = b.tolerance(default_rigidity_tolerance::<f64>());
    let pose = usize::from(b.u8());

    let default = Displacement::from_matrix(&m);
    if exact && default.is_err() {
        out.push(format!(
            "from_matrix rejects an exact pose: {default:?} for {m:?}"
        ));
    }
    validate(
        &m,
        default,
        default_rigidity_tolerance(),
        0,
        1e-9,
        "f64 from_matrix",
        &mut out,
    );
    let given = Displacement::from_matrix_with_tolerance(&m, tol, pose);
    let what = format!(
        "{}f64 from_matrix_with_tolerance(tol = {tol:e})",
        tolerance_tag(tol)
    );
    validate(&m, given, tol, pose, 1e-9, &what, &mut out);

    // f32: the same matrix rounded, and an f32 tolerance.
    let m32: [[f32; 4]; 4] = m.map(|r| r.map(|v| v as f32));
    let tol32 = if b.bool() {
        b.f32()
    } else {
        default_rigidity_tolerance::<f32>()
    };
    let d32 = Displacement::from_matrix(&m32);
    validate(
        &m32,
        d32,
        default_rigidity_tolerance(),
        0,
        1e-5,
        "f32 from_matrix",
        &mut out,
    );
    let g32 = Displacement::from_matrix_with_tolerance(&m32, tol32, pose);
    let what = format!(
        "{}f32 from_matrix_with_tolerance(tol = {tol32:e})",
        tolerance_tag(f64::from(tol32))
    );
    validate(&m32, g32, tol32, pose, 1e-5, &what, &mut out);
    out
}

/// The tag of findings of `from_matrix_with_tolerance` with an infinite tolerance.
pub const INFINITE_TOLERANCE: &str = "[infinite-tolerance] ";

fn tolerance_tag(tol: f64) -> &'static str {
    if tol == f64::INFINITY {
        INFINITE_TOLERANCE
    } else {
        ""
    }
}

fn validate<T: Real>(
    m: &[[T; 4]; 4],
    r: study_core::Result<Displacement<T>>,
    tol: T,
    pose: usize,
    rigid_tol: f64,
    what: &str,
    out: &mut Findings,
) {
    use study_core::Error;
    let finite = m.iter().flatten().all(|v| v.is_finite());
    let mf: [[f64; 4]; 4] = m.map(to64);
    let (dev_in, det_in) = rigidity(&block(m));
    let tol64 = tol.to_f64();
    match r {
        Ok(d) => {
            check_displacement(&d, rigid_tol, what, out);
            if !finite {
                out.push(format!("{what}: accepts a non-finite matrix {mf:?}"));
            }
            let p = to64(d.translation());
            if p != [mf[0][3], mf[1][3], mf[2][3]] {
                out.push(format!("{what}: translation changed to {p:?} from {mf:?}"));
            }
            // A nearly orthonormal block may only be moved by about its own deviation.
            if dev_in <= 1e-3 {
                let r = d.rotation();
                let moved = max_abs((0..9).map(|k| r[k / 3][k % 3].to_f64() - mf[k / 3][k % 3]));
                let allowed = 8.0 * dev_in + 16.0 * T::EPSILON.to_f64();
                if !(moved <= allowed) {
                    out.push(format!(
                        "{what}: rotation moved by {moved:e} > {allowed:e} (input deviation {dev_in:e}) for {mf:?}"
                    ));
                }
            }
            // What it returns, it accepts again (exactly rigid up to rounding).
            let again = Displacement::from_matrix(&d.to_matrix());
            if again.is_err() {
                out.push(format!(
                    "{what}: its own result is rejected: {again:?} for {mf:?}"
                ));
            }
        }
        Err(e) => {
            let named = match e {
                Error::NonFinitePose { pose: p } => p == pose && !finite,
                Error::NotAffine { pose: p, deviation } => {
                    p == pose && finite && !(deviation <= tol64)
                }
                Error::NotOrthonormal { pose: p, deviation } => {
                    p == pose && finite && !(deviation <= tol64)
                }
                Error::Mirrored { pose: p } => {
                    let size = max_abs((0..9).map(|k| mf[k / 3][k % 3])).max(1.0);
                    p == pose && finite && det_in <= 1e-6 * size * size * size
                }
                // A negative, NaN or infinite tolerance is itself bad input.
                Error::InvalidTolerance { .. } => !(0.0..0.5).contains(&tol64),
                _ => false,
            };
            if !named {
                out.push(format!(
                    "{what}: wrong error {e:?} (tol {tol64:e}, det {det_in}, dev {dev_in:e}) for {mf:?}"
                ));
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Target `study_mapping`
// ---------------------------------------------------------------------------------------

/// A finding unless `a` and `b` are the same projective point within `tol` (relative).
fn same_point(a: &[f64; 8], b: &[f64; 8], tol: f64) -> bool {
    let na = max_abs(*a);
    let nb = max_abs(*b);
    if !(na > 0.0 && nb > 0.0) {
        return false;
    }
    let (x, y) = (a.map(|v| v / na), b.map(|v| v / nb));
    let plus = max_abs((0..8).map(|k| x[k] - y[k]));
    let minus = max_abs((0..8).map(|k| x[k] + y[k]));
    plus.min(minus) <= tol
}

fn pose_close(a: &Displacement<f64>, b: &Displacement<f64>, rel: f64) -> bool {
    let scale = 1.0 + max_abs(a.translation()).max(max_abs(b.translation()));
    let (x, y) = (a.to_matrix(), b.to_matrix());
    (0..3).all(|i| {
        (0..3).all(|j| (x[i][j] - y[i][j]).abs() <= rel) && (x[i][3] - y[i][3]).abs() <= rel * scale
    })
}

/// A pose for the mapping: from a decoded matrix if it validates, else a decoded rigid one.
fn some_pose(b: &mut Bytes<'_>) -> Displacement<f64> {
    if b.bool() {
        let m = b.matrix();
        Displacement::from_matrix(&m).unwrap_or_else(|_| b.rigid())
    } else {
        b.rigid()
    }
}

/// Study's mapping and its inverse on arbitrary 8-vectors and on poses.
///
/// Findings: an `Ok` of `to_displacement`, `to_matrix`, `normalized` that is not finite,
/// not rigid or not the same point; `check_on_quadric` accepting a point `to_displacement`
/// rejects; the round trip pose → point → pose off by more than `1e-9` (relative to the
/// translation); `FrameChange::apply` not giving `F T G`; `is_conjugate` wrong on a pure
/// rotation or on a screw clearly away from one.
pub fn check_study_mapping(data: &[u8]) -> Findings {
    let mut b = Bytes::new(data);
    let mut out = Findings::new();

    // Arbitrary 8-vectors: raw, or a pose's point perturbed, or scaled.
    let a: [f64; 8] = match b.u8() % 3 {
        0 => core::array::from_fn(|_| b.f64()),
        1 => {
            let mut a = Biquaternion::from_displacement(&some_pose(&mut b)).to_array();
            let k = usize::from(b.u8() % 8);
            a[k] = b.f64();
            a
        }
        _ => {
            let s = b.f64();
            let pose = some_pose(&mut b);
            let unit = Biquaternion::from_displacement(&pose);
            let a = unit.scale(s);
            // "Every function accepts any nonzero representative": a nonzero finite multiple
            // whose coordinates did not underflow is the same pose.
            let kept = (0..8).all(|k| {
                let (u, v) = (unit.to_array()[k], a.to_array()[k]);
                u == 0.0 || (v.is_finite() && v.abs() >= f64::MIN_POSITIVE)
            });
            if kept && s != 0.0 && max_abs(pose.translation()) <= 1e6 {
                let tag = extreme_tag(&a.to_array());
                match a.to_displacement() {
                    Ok(d) if pose_close(&d, &pose, 1e-9) => {}
                    other => out.push(format!(
                        "{tag}to_displacement of the representative {:?} (scale {s:e}): {other:?}, want {pose:?}",
                        a.to_array()
                    )),
                }
            }
            a.to_array()
        }
    };
    let q = Biquaternion::from_array(a);
    let tol = b.f64();
    vector_checks(&q, tol, &mut out);

    // Poses: the mapping, the round trip, frame changes, conjugacy.
    let t = some_pose(&mut b);
    let f = some_pose(&mut b);
    let g = some_pose(&mut b);
    let at = Biquaternion::from_displacement(&t);
    let arr = at.to_array();
    let sane = |d: &Displacement<f64>| max_abs(d.translation()) <= 1e6;
    if !at.is_finite() {
        out.push(format!("from_displacement: not finite {arr:?} for {t:?}"));
    } else {
        let pn = at.primal.norm();
        if !((pn - 1.0).abs() <= 1e-12) {
            out.push(format!("from_displacement: |p| = {pn} for {t:?}"));
        }
        if sane(&t) {
            if let Err(e) = at.check_on_quadric(1e-12) {
                out.push(format!(
                    "from_displacement: off the quadric ({e:?}) for {t:?}"
                ));
            }
            match at.to_displacement() {
                Ok(back) if pose_close(&back, &t, 1e-9) => {}
                other => out.push(format!("round trip: {other:?} for {t:?}")),
            }
            if !study::is_conjugate(&at, &at, 1e-9) {
                out.push(format!("is_conjugate(a, a) is false for {t:?}"));
            }
        }
    }
    let tau = FrameChange::new(&f, &g);
    let moved = tau.apply(&at);
    if moved.to_array() != tau.apply_array(&arr) {
        out.push("FrameChange::apply and apply_array differ".to_string());
    }
    if sane(&t) && sane(&f) && sane(&g) {
        let expect = f * t * g;
        if sane(&expect) && max_abs(expect.translation()) <= 1e3 {
            match moved.to_displacement() {
                Ok(d) if pose_close(&d, &expect, 1e-9) => {}
                other => out.push(format!(
                    "FrameChange::apply: {other:?}, expected {expect:?} (F {f:?}, T {t:?}, G {g:?})"
                )),
            }
        }
        if let Some(inv) = tau.try_inverse() {
            let back = inv.apply(&moved).to_array();
            if max_abs(expect.translation()) <= 1e3 && !same_point(&back, &arr, 1e-9) {
                out.push(format!("FrameChange inverse: {back:?} is not {arr:?}"));
            }
        }
    }
    // Conjugacy, Theorem 2 (a): T and T S with S a rotation about an axis through the
    // origin (conjugate), or a screw about it with |d sin(θ/2)|/4 well above the tolerance.
    if max_abs(t.translation()) <= 1e3 {
        let axis = [b.nice(), b.nice(), b.nice()];
        let theta = b.nice();
        let shift = b.nice();
        let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        if n > 1e-3 && theta.abs() > 1e-3 {
            let u = axis.map(|v| v / n);
            let rot = Displacement::from_axis_angle(u, theta, [0.0; 3]).unwrap();
            let ar = Biquaternion::from_displacement(&(t * rot));
            if !study::is_conjugate(&at, &ar, 1e-9) {
                out.push(format!(
                    "is_conjugate false for a pure relative rotation: {t:?}, {rot:?}"
                ));
            }
            let screw = Displacement::from_axis_angle(u, theta, u.map(|v| v * shift)).unwrap();
            let asc = Biquaternion::from_displacement(&(t * screw));
            let form = (shift * (theta / 2.0).sin()).abs() / 4.0;
            let norms = at.euclidean_norm() * asc.euclidean_norm();
            if form > 1e-6 * norms && study::is_conjugate(&at, &asc, 1e-9) {
                out.push(format!("is_conjugate true for a screw: {t:?}, {screw:?}"));
            }
            let value = study::bilinear(&arr, &asc.to_array()).abs();
            if (value - form).abs() > 1e-12 * (1.0 + norms) {
                out.push(format!("<a, b> = {value} but |d sin(θ/2)|/4 = {form}"));
            }
        }
    }
    // Arbitrary second point and tolerance: must not panic.
    let other: [f64; 8] = core::array::from_fn(|_| b.f64());
    let _ = study::is_conjugate(&q, &Biquaternion::from_array(other), tol);

    // f32: the same vector rounded.
    let q32 = Biquaternion::from_array(a.map(|v| v as f32));
    if let Ok(d) = q32.to_displacement() {
        check_displacement(&d, 1e-5, "f32 to_displacement", &mut out);
    }
    if let Ok(n) = q32.normalized()
        && !n.is_finite()
    {
        out.push(format!("f32 normalized: not finite {n:?}"));
    }
    let _ = q32.check_on_quadric(tol as f32);
    let _ = q32.paper_matrix();
    out
}

/// The tag of findings on coordinates so small or large that their squares leave the
/// normal range (primal part below 1e-150 or a coordinate above 1e150).
pub const EXTREME_SCALE: &str = "[extreme-scale] ";

fn extreme_tag(a: &[f64; 8]) -> &'static str {
    let pmax = max_abs(a[..4].iter().copied());
    if pmax < 1e-150 || max_abs(*a) > 1e150 {
        EXTREME_SCALE
    } else {
        ""
    }
}

/// The tag of findings on motions with knot intervals so short (below `1e6 / MAX`) that
/// speeds overflow.
pub const TINY_SPAN: &str = "[tiny-knot-span] ";

fn span_tag<T: Real>(segments: &[Segment<T>]) -> &'static str {
    let single = T::EPSILON.to_f64() > 1e-10;
    let limit = 1e6
        / if single {
            f64::from(f32::MAX)
        } else {
            f64::MAX
        };
    let tiny = segments.iter().any(|s| {
        let k = to64(s.knots());
        !(k[1] - k[0] >= limit && k[2] - k[1] >= limit)
    });
    if tiny { TINY_SPAN } else { "" }
}

/// [`EXTREME_SCALE`] for homogeneous Study coordinates of `T` whose squares leave the normal
/// range (with a margin of 1e3): primal part too small or a coordinate too large.
fn homogeneous_tag<T: Real>(c: &[T; 8]) -> &'static str {
    let single = T::EPSILON.to_f64() > 1e-10;
    let (min, max) = if single {
        (f64::from(f32::MIN_POSITIVE), f64::from(f32::MAX))
    } else {
        (f64::MIN_POSITIVE, f64::MAX)
    };
    let c = to64(*c);
    let pmax = max_abs(c[..4].iter().copied());
    if pmax < 1e3 * min.sqrt() || max_abs(c) > 1e-3 * max.sqrt() {
        EXTREME_SCALE
    } else {
        ""
    }
}

fn vector_checks(q: &Biquaternion<f64>, tol: f64, out: &mut Findings) {
    let a = q.to_array();
    let tag = extreme_tag(&a);
    let mut out_local = Findings::new();
    vector_checks_untagged(q, tol, &mut out_local);
    out.extend(out_local.into_iter().map(|f| format!("{tag}{f}")));
}

fn vector_checks_untagged(q: &Biquaternion<f64>, tol: f64, out: &mut Findings) {
    let a = q.to_array();
    let disp = q.to_displacement();
    if let Ok(d) = &disp {
        check_displacement(d, 1e-9, "to_displacement", out);
    }
    match (q.to_matrix(), &disp) {
        (Ok(m), Ok(d)) if m == d.to_matrix() => {}
        (Err(e), Err(f)) if same_error(&e, f) => {}
        (m, d) => out.push(format!(
            "to_matrix {m:?} disagrees with to_displacement {d:?}"
        )),
    }
    let norm = q.normalized();
    if let Ok(n) = &norm {
        let na = n.to_array();
        let pn = n.primal.norm();
        // The largest-magnitude primal component is positive (up to rounding ties).
        let largest = max_abs(na[..4].iter().copied());
        let pivot_positive = na[..4]
            .iter()
            .any(|&v| v > 0.0 && v >= largest * (1.0 - 1e-12));
        if !n.is_finite() || !((pn - 1.0).abs() <= 1e-12) || !pivot_positive {
            out.push(format!("normalized: {na:?} (|p| = {pn}) for {a:?}"));
        } else if !same_point(&na, &a, 1e-12) {
            out.push(format!("normalized: {na:?} is not the point {a:?}"));
        }
    }
    if norm.is_ok() != disp.is_ok() {
        out.push(format!(
            "normalized {norm:?} and to_displacement {disp:?} disagree for {a:?}"
        ));
    }
    let _ = q.paper_matrix();
    let _ = q.quadric_residual();
    let on = q.check_on_quadric(tol);
    if on.is_ok() && disp.is_err() {
        out.push(format!(
            "check_on_quadric accepts {a:?} (tol {tol}) but to_displacement says {disp:?}"
        ));
    }
    // On the quadric the mapping is a bijection: point -> pose -> point.
    if let (Ok(()), Ok(d), Ok(n)) = (q.check_on_quadric(1e-13), &disp, &norm) {
        let dual = n.dual.norm();
        if dual <= 1e6 {
            let back = Biquaternion::from_displacement(d).to_array();
            // The projection onto the quadric moves the dual part by up to 1e-13 |a|² / |p|.
            let allowed = 1e-9 + 4e-13 * (1.0 + dual) * (1.0 + dual);
            if !same_point(&back, &n.to_array(), allowed) {
                out.push(format!("point -> pose -> point: {back:?} is not {a:?}"));
            }
        }
    }
    // The paper matrix of a normalised point is [[1, 0], [p, R]] of its pose.
    if let (Ok(n), Ok(d)) = (&norm, &disp) {
        let h = n.paper_matrix();
        let pm = d.to_paper_matrix();
        let scale = 1.0 + max_abs(d.translation());
        let ok = (0..4).all(|i| (0..4).all(|j| (h[i][j] - pm[i][j]).abs() <= 1e-9 * scale));
        if !ok && d.translation().iter().all(|v| v.is_finite()) {
            out.push(format!("paper_matrix {h:?} disagrees with the pose {pm:?}"));
        }
    }
}

// ---------------------------------------------------------------------------------------
// Target `spline`
// ---------------------------------------------------------------------------------------

/// Capacity of the fixed buffer handed to `build_motion_into`.
const CAPACITY: usize = 6;

/// Spline construction and evaluation.
///
/// Up to 20 matrices (many invalid, some repeated or differing from their predecessor by a
/// pure rotation or translation, sometimes spherical or planar data), optional parameters,
/// options; the motion through `MotionSpline::from_matrices`, `MotionSpline::new`,
/// `MotionSpline::with_rule` and `build_motion_into`; evaluation of every function of
/// `MotionCurve` at arbitrary parameters, the knots and their neighbours.
///
/// Findings: the builders disagreeing; an `Ok` evaluation that is not finite or not rigid;
/// the batch functions disagreeing with the single ones; and, for well-scaled data (valid
/// poses with translations up to 1e3, parameters spanning 1e-3 to 1e3 with gaps at least
/// 1e-3 of the span, default tolerances or stricter, design parameters not within 1 % of
/// their interval's ends), a motion that misses a pose at its parameter by more than 1e-6
/// (relative to the translations).
pub fn check_spline(data: &[u8]) -> Findings {
    let mut b = Bytes::new(data);
    let mut out = Findings::new();
    stats::bump(&stats::SPLINE_INPUTS, 1);
    let n = usize::from(b.u8() % 21);
    let mats = pose_sequence(&mut b, n);

    // Parameters.
    let params: Option<Vec<f64>> = match b.u8() % 5 {
        0 | 1 => None,
        2 => {
            let len = match b.u8() % 8 {
                0 => n.saturating_sub(1),
                1 => n + 1,
                _ => n,
            };
            Some((0..len).map(|_| b.f64()).collect())
        }
        3 => {
            let mut t = b.nice() * 100.0;
            Some(
                (0..n)
                    .map(|_| {
                        let v = t;
                        t += match b.u8() % 8 {
                            0 => b.f64(),
                            1 => 1e-9 * b.fraction(),
                            2 => 1e6 * b.fraction(),
                            _ => b.nice().abs() + 1e-3,
                        };
                        v
                    })
                    .collect(),
            )
        }
        _ => {
            let (offset, step) = (b.f64(), b.f64());
            Some((0..n).map(|i| offset + step * i as f64).collect())
        }
    };
    let rule = if b.bool() {
        ParameterRule::Uniform
    } else {
        ParameterRule::ChordLength {
            length_scale: b.f64(),
        }
    };
    let continuity = if b.bool() {
        Continuity::C1
    } else {
        Continuity::Gc1
    };
    let image = match b.u8() % 8 {
        0 => ImageChoice::Study,
        1 => ImageChoice::Sphere,
        2 => ImageChoice::Cylinder,
        _ => ImageChoice::Auto,
    };
    let knots: Vec<f64> = params
        .clone()
        .unwrap_or_else(|| (0..n).map(|i| i as f64).collect());
    let ext = extended_knots(&knots);
    let joints = (ext.len() / 2).saturating_sub(1);
    let mut design_sane = true;
    let design: Option<Vec<[f64; 2]>> = match b.u8() % 4 {
        0 => {
            let len = usize::from(b.u8() % 11);
            design_sane = false;
            Some((0..len).map(|_| [b.f64(), b.f64()]).collect())
        }
        1 if joints > 0 && ext.len() >= 2 * joints + 3 => Some(
            (0..joints)
                .map(|j| {
                    let (f3, f1) = (b.fraction(), b.fraction());
                    if !(0.01..=0.99).contains(&f3) || !(0.01..=0.99).contains(&f1) {
                        design_sane = false;
                    }
                    let k = |m: usize| ext[2 * j + m];
                    [k(1) + f3 * (k(2) - k(1)), k(2) + f1 * (k(3) - k(2))]
                })
                .collect(),
        ),
        _ => None,
    };
    let end_poses = if b.u8().is_multiple_of(4) {
        Some([b.rigid(), b.rigid()])
    } else {
        None
    };
    let tolerance = b.tolerance(default_condition_tolerance::<f64>());
    let image_tolerance = b.tolerance(QbOptions::<f64>::default().image_tolerance);
    let options = MotionOptions {
        construction: Construction::Qb(QbOptions {
            continuity,
            design_parameters: design.as_deref(),
            end_poses,
            image,
            tolerance,
            image_tolerance,
        }),
        ..MotionOptions::algorithm1()
    };
    let ts = eval_parameters(&mut b, &knots);
    let xs: Vec<[f64; 3]> = (0..usize::from(b.u8() % 4))
        .map(|_| [b.nice(), b.nice(), b.nice()])
        .collect();

    // Build.
    let from_mats = MotionSpline::from_matrices(&mats, params.as_deref(), &options);
    let valid: Vec<Displacement<f64>> = mats
        .iter()
        .filter_map(|m| Displacement::from_matrix(m).ok())
        .collect();
    let all_valid = valid.len() == mats.len();
    let new = MotionSpline::new(&valid, params.as_deref(), &options);
    if let Err(e) = &new {
        stats::error(e);
    }
    if all_valid && !same_motion(&from_mats, &new) {
        out.push(format!(
            "from_matrices {:?} differs from new {:?}",
            from_mats.as_ref().err(),
            new.as_ref().err()
        ));
    }
    if !all_valid && from_mats.is_ok() {
        out.push("from_matrices accepts an invalid matrix".to_string());
    }
    let ruled = MotionSpline::with_rule(&valid, None, rule, &options);

    let mut storage = [Segment::<f64>::placeholder(); CAPACITY];
    let uniform: Vec<f64> = (0..valid.len()).map(|i| i as f64).collect();
    let bparams = params.as_deref().unwrap_or(&uniform);
    let into = build_motion_into(&valid, bparams, &options, &mut storage, &mut []);
    match (&into, &new) {
        (Ok(m), Ok(s)) => {
            if m.segments() != s.segments() || m.image() != s.image() {
                out.push("build_motion_into and MotionSpline::new build different motions".into());
            }
        }
        (Err(study_core::Error::CapacityExceeded { needed, capacity }), _) => {
            if *needed <= *capacity || *capacity != CAPACITY {
                out.push(format!("wrong CapacityExceeded {{ {needed}, {capacity} }}"));
            }
        }
        (Err(e), Err(f)) if same_error(e, f) => {}
        (i, s) => out.push(format!(
            "build_motion_into {:?} vs new {:?}",
            i.as_ref().err(),
            s.as_ref().err()
        )),
    }

    // Evaluate.
    let well_scaled = all_valid
        && n >= 3
        && design_sane
        && tolerance >= default_condition_tolerance::<f64>()
        && image_tolerance <= QbOptions::<f64>::default().image_tolerance
        && image_tolerance >= 0.0
        && valid.iter().all(|d| max_abs(d.translation()) <= 1e3)
        && end_poses.is_none_or(|e| e.iter().all(|d| max_abs(d.translation()) <= 1e3));
    if let Ok(m) = &new {
        let sane = well_scaled && knots_sane(m.params());
        stats::bump(&stats::SPLINE_BUILT, 1);
        evaluate(m, &ts, &xs, 1e-9, sane, "new", &mut out);
        if sane {
            stats::bump(&stats::SPLINE_INTERPOLATION_CHECKED, 1);
            stats::bump(&stats::POSES_CHECKED, valid.len());
            interpolates(m, &valid, m.params(), "new", &mut out);
            if continuity == Continuity::C1 && design.is_none() {
                c1_at_joints(m, "new", &mut out);
            }
        }
    }
    if let Ok(m) = &ruled {
        // Design parameters were chosen for the given or uniform parameters, not these.
        let sane = well_scaled && design.is_none() && knots_sane(m.params());
        evaluate(m, &ts, &xs, 1e-9, sane, "with_rule", &mut out);
        if sane {
            interpolates(m, &valid, m.params(), "with_rule", &mut out);
        }
    }
    if let Ok(m) = &into {
        evaluate(m, &ts, &xs, 1e-9, false, "build_motion_into", &mut out);
    }

    // f32: the same matrices and parameters rounded.
    let mats32: Vec<[[f32; 4]; 4]> = mats
        .iter()
        .map(|m| m.map(|r| r.map(|v| v as f32)))
        .collect();
    let params32: Option<Vec<f32>> = params
        .as_ref()
        .map(|p| p.iter().map(|v| *v as f32).collect());
    let design32: Option<Vec<[f32; 2]>> = design
        .as_ref()
        .map(|d| d.iter().map(|p| p.map(|v| v as f32)).collect());
    let options32 = MotionOptions {
        construction: Construction::Qb(QbOptions {
            continuity,
            design_parameters: design32.as_deref(),
            end_poses: None,
            image,
            tolerance: tolerance as f32,
            image_tolerance: image_tolerance as f32,
        }),
        ..MotionOptions::algorithm1()
    };
    if std::env::var_os("FUZZ_DUMP").is_some() {
        eprintln!(
            "matrices: {mats:?}\nparams: {params:?}\noptions: {options:?}\nts: {ts:?}\nxs: {xs:?}\n\
             f32 matrices: {mats32:?}\nf32 params: {params32:?}\nf32 options: {options32:?}"
        );
    }
    if let Ok(m) = MotionSpline::from_matrices(&mats32, params32.as_deref(), &options32) {
        let ts32: Vec<f32> = ts.iter().map(|v| *v as f32).collect();
        let xs32: Vec<[f32; 3]> = xs.iter().map(|x| x.map(|v| v as f32)).collect();
        evaluate(&m, &ts32, &xs32, 1e-4, false, "f32", &mut out);
    }
    out
}

/// The same result: the same error, or motions with the same segments, parameters, image.
fn same_motion(
    a: &study_core::Result<MotionSpline<f64>>,
    b: &study_core::Result<MotionSpline<f64>>,
) -> bool {
    match (a, b) {
        (Ok(x), Ok(y)) => {
            x.segments() == y.segments() && x.params() == y.params() && x.image() == y.image()
        }
        (Err(e), Err(f)) => same_error(e, f),
        _ => false,
    }
}

/// The knots of the sequence Algorithm 1 works on (a point inserted for an odd count).
fn extended_knots(knots: &[f64]) -> Vec<f64> {
    let mut ext = knots.to_vec();
    let n = knots.len();
    if n >= 3 && n.is_multiple_of(2) {
        let t = (knots[n - 2] + knots[n - 1]) * 0.5;
        ext.insert(n - 1, t);
    }
    ext
}

fn knots_sane(t: &[f64]) -> bool {
    let (Some(first), Some(last)) = (t.first(), t.last()) else {
        return false;
    };
    let span = last - first;
    (1e-3..=1e3).contains(&span)
        && first.abs() <= 1e3
        && t.windows(2).all(|w| w[1] - w[0] >= 1e-3 * span)
}

/// Up to `n` matrices with structure: general, spherical or planar data (in some frame),
/// poses repeated or differing from the previous one by a pure rotation or translation.
fn pose_sequence(b: &mut Bytes<'_>, n: usize) -> Vec<[[f64; 4]; 4]> {
    let kind = b.u8() % 6;
    let (f, g) = (b.rigid(), b.rigid());
    // A smooth motion, as a planner or a sensor gives: axis, angle and position change
    // steadily with the index.
    let axis0 = [b.nice(), b.nice(), b.nice()];
    let axis1 = [b.nice(), b.nice(), b.nice()].map(|v| v * 0.25);
    let (phase, speed) = (b.nice(), b.nice() * 0.25);
    let v = [b.nice(), b.nice(), b.nice()];
    let acc = [b.nice(), b.nice(), b.nice()].map(|v| v * 0.1);
    let reach = match b.u8() % 8 {
        0 => 1e3,
        1 => 1e-3,
        _ => 1.0,
    };
    let mut mats: Vec<[[f64; 4]; 4]> = Vec::with_capacity(n);
    for i in 0..n {
        let prev = (i > 0).then(|| mats[i - 1]);
        let s = i as f64;
        let m = match (b.u8() % 16, prev) {
            (0, Some(p)) => p,
            (1, Some(p)) => {
                let rot = Displacement::from_axis_angle(
                    [b.nice(), b.nice(), b.nice()],
                    b.nice(),
                    [0.0; 3],
                )
                .unwrap_or_default();
                match Displacement::from_matrix(&p) {
                    Ok(d) => (d * rot).to_matrix(),
                    Err(_) => p,
                }
            }
            (2, Some(p)) => {
                let mut p = p;
                p[0][3] += b.nice();
                p[1][3] += b.nice();
                p[2][3] += b.nice();
                p
            }
            (3, _) => b.matrix(),
            _ => match kind {
                0 => b.rigid().to_matrix(),
                1 => {
                    let r = Displacement::from_axis_angle(
                        [b.nice(), b.nice(), b.nice()],
                        b.nice(),
                        [0.0; 3],
                    )
                    .unwrap_or_default();
                    (f * r * g).to_matrix()
                }
                2 => {
                    let r = Displacement::from_axis_angle(
                        [0.0, 0.0, 1.0],
                        b.nice(),
                        [b.nice(), b.nice(), 0.0],
                    )
                    .unwrap_or_default();
                    (f * r * g).to_matrix()
                }
                _ => {
                    let axis = [0, 1, 2].map(|k| axis0[k] + axis1[k] * s);
                    let p = [0, 1, 2].map(|k| (v[k] * s + acc[k] * s * s) * reach);
                    Displacement::from_axis_angle(axis, phase + speed * s, p)
                        .unwrap_or_else(|_| Displacement::from_translation(p))
                        .to_matrix()
                }
            },
        };
        mats.push(m);
    }
    mats
}

/// Evaluation parameters: arbitrary ones, the knots, their floating-point neighbours, the
/// midpoints.
fn eval_parameters(b: &mut Bytes<'_>, knots: &[f64]) -> Vec<f64> {
    let mut ts: Vec<f64> = (0..usize::from(b.u8() % 8)).map(|_| b.f64()).collect();
    for w in knots.windows(2) {
        ts.push((w[0] + w[1]) * 0.5);
    }
    for &t in knots {
        ts.extend([t, t.next_down(), t.next_up()]);
    }
    if b.bool() {
        ts.reverse();
    }
    ts
}

fn twist_finite<T: Real>(t: &study_core::Twist<T>) -> bool {
    t.to_array().iter().all(|v| v.is_finite())
}

/// Every evaluation function at every parameter: `Ok` results finite and rigid, the batch
/// functions equal to the single ones, in-range parameters accepted.
fn evaluate<T: Real, M: MotionCurve<T>>(
    m: &M,
    ts: &[T],
    xs: &[[T; 3]],
    rigid_tol: f64,
    well_scaled: bool,
    what: &str,
    out: &mut Findings,
) {
    let segments = m.segments();
    let (t0, tn) = m.parameter_range();
    if segments.is_empty() || !(t0.to_f64() < tn.to_f64()) {
        out.push(format!(
            "{what}: Ok motion with range ({t0}, {tn}), {} segments",
            segments.len()
        ));
        return;
    }
    let mut any_extreme = false;
    let what = &format!("{}{what}", span_tag(segments));
    for &t in ts {
        let te = t.to_f64();
        let tag = m.study(t).map(|c| homogeneous_tag(&c)).unwrap_or("");
        any_extreme |= !tag.is_empty();
        let what = &format!("{tag}{what}");
        let inside = t >= t0 && t <= tn;
        match m.segment_index(t) {
            Ok(i) if i < segments.len() => {
                let k = segments[i].knots();
                let ok = (i == 0 || t >= k[0]) && (i + 1 == segments.len() || t < k[2]);
                if !ok {
                    out.push(format!(
                        "{what}: segment_index({te:e}) = {i} with knots {k:?}"
                    ));
                }
            }
            Ok(i) => out.push(format!("{what}: segment_index({te:e}) = {i} out of bounds")),
            Err(e) if inside => out.push(format!("{what}: in-range t = {te:e} rejected: {e:?}")),
            Err(_) => {}
        }
        let mat = m.matrix(t);
        if let Ok(x) = &mat {
            check_pose_matrix(x, rigid_tol, &format!("{what}: matrix({te:e})"), out);
        }
        if let Ok(d) = m.displacement(t) {
            check_displacement(&d, rigid_tol, &format!("{what}: displacement({te:e})"), out);
        }
        if let Ok(s) = m.study_point(t) {
            let pn = s.primal.norm().to_f64();
            if !s.is_finite() || !((pn - 1.0).abs() <= rigid_tol) {
                out.push(format!("{what}: study_point({te:e}) = {s:?}"));
            }
        }
        let tw = m.twist(t);
        if let Ok(x) = &tw
            && !twist_finite(x)
        {
            out.push(format!("{what}: twist({te:e}) = {x:?}"));
        }
        let bt = m.body_twist(t);
        if let Ok(x) = &bt
            && !twist_finite(x)
        {
            out.push(format!("{what}: body_twist({te:e}) = {x:?}"));
        }
        for x in xs {
            if let Ok(p) = m.point(t, *x)
                && !p.iter().all(|v| v.is_finite())
            {
                out.push(format!("{what}: point({te:e}, {x:?}) = {p:?}"));
            }
        }
        if let Ok(i) = m.segment_index(t) {
            // Segment-level evaluation, also outside the segment's interval.
            let _ = segments[i].matrix(t);
            let _ = segments[(i + 1) % segments.len()].matrix(t);
            let _ = segments[i].twist(t);
        }
        if well_scaled && inside && mat.is_err() {
            // The builder promised a motion over the whole range.
            out.push(format!(
                "{what}: matrix({te:e}) inside the range fails: {mat:?}"
            ));
        }
    }
    // Batch evaluation agrees with single evaluation.
    let what = &format!("{}{what}", if any_extreme { EXTREME_SCALE } else { "" });
    let mut mats = vec![[[T::ZERO; 4]; 4]; ts.len()];
    if let Ok(()) = m.matrices_into(ts, &mut mats) {
        for (t, x) in ts.iter().zip(&mats) {
            if m.matrix(*t).as_ref() != Ok(x) {
                out.push(format!(
                    "{what}: matrices_into at {:e} differs from matrix",
                    t.to_f64()
                ));
            }
        }
    }
    let mut short = vec![[[T::ZERO; 4]; 4]; ts.len() + 1];
    if m.matrices_into(ts, &mut short).is_ok() {
        out.push(format!(
            "{what}: matrices_into accepts a buffer of the wrong length"
        ));
    }
    for body in [false, true] {
        let mut tws = vec![study_core::Twist::<T>::default(); ts.len()];
        if let Ok(()) = m.twists_into(ts, body, &mut tws) {
            for (t, x) in ts.iter().zip(&tws) {
                let single = if body { m.body_twist(*t) } else { m.twist(*t) };
                if single.as_ref() != Ok(x) {
                    out.push(format!(
                        "{what}: twists_into(body = {body}) at {:e} differs",
                        t.to_f64()
                    ));
                }
            }
        }
    }
    let mut pts = vec![[T::ZERO; 3]; ts.len() * xs.len()];
    if let Ok(()) = m.points_into(ts, xs, &mut pts)
        && !pts.iter().flatten().all(|v| v.is_finite())
    {
        out.push(format!("{what}: points_into gives non-finite points"));
    }
    let mut st = vec![[T::ZERO; 8]; ts.len()];
    let _ = m.study_into(ts, &mut st);
}

/// With the default C¹ design parameters the twists on both sides of every joint are equal
/// ("for any data", `spline::c1_partner`): relative 1e-6.
fn c1_at_joints<M: MotionCurve<f64>>(m: &M, what: &str, out: &mut Findings) {
    for (i, w) in m.segments().windows(2).enumerate() {
        let t = w[0].knots()[2];
        if let (Ok(l), Ok(r)) = (w[0].twist(t), w[1].twist(t)) {
            let (l, r) = (l.to_array(), r.to_array());
            let size = l.iter().chain(&r).map(|v| v * v).sum::<f64>().sqrt();
            let diff = (0..6).map(|k| (l[k] - r[k]).powi(2)).sum::<f64>().sqrt();
            if !(diff <= 1e-6 * size) {
                out.push(format!(
                    "{what}: C¹ motion has a twist jump of {:e} (relative) at joint {i}, t = {t}: {l:?} vs {r:?}",
                    diff / size
                ));
            }
        }
    }
}

/// The motion passes through pose `i` at `t_i` (relative 1e-6).
fn interpolates<M: MotionCurve<f64>>(
    m: &M,
    poses: &[Displacement<f64>],
    params: &[f64],
    what: &str,
    out: &mut Findings,
) {
    let scale = 1.0
        + poses
            .iter()
            .map(|d| max_abs(d.translation()))
            .fold(0.0, f64::max);
    for (i, (pose, &t)) in poses.iter().zip(params).enumerate() {
        match m.displacement(t) {
            Ok(d) => {
                let (x, y) = (d.to_matrix(), pose.to_matrix());
                let err = max_abs((0..12).map(|k| {
                    let (r, c) = (k / 4, k % 4);
                    let e = x[r][c] - y[r][c];
                    if c == 3 { e / scale } else { e }
                }));
                if !(err <= 1e-6) {
                    out.push(format!(
                        "{what}: misses pose {i} at t = {t} by {err:e} (relative): got {x:?}, want {y:?}"
                    ));
                }
            }
            Err(e) => out.push(format!("{what}: pose {i} at t = {t}: {e:?}")),
        }
    }
}

// ---------------------------------------------------------------------------------------
// Retiming
// ---------------------------------------------------------------------------------------

/// A limit: none, a well-scaled one, or anything (hostile values frequent).
fn some_limit(b: &mut Bytes<'_>) -> Option<f64> {
    match b.u8() % 8 {
        0 | 1 => None,
        2 => Some(b.f64()),
        3 => Some(10f64.powi(i32::from(b.i8() % 12))),
        _ => Some(b.nice().abs() * 4.0 + 1e-3),
    }
}

/// Retiming (`retime`, feature `std` also `retime_on_threads`) of a motion through a few
/// poses of either construction under any limits, body points and ends: never a panic; where
/// it gives a law, the law passes through the poses in order in a finite positive time, rests
/// where asked, and on well-scaled input its certified bounds are at most the limits and
/// above the quantities sampled on every cell (the claims of `motion/retime`).
pub fn check_retime(data: &[u8]) -> Findings {
    use study_core::{Boundary, RetimeLimits, retime};
    let mut b = Bytes::new(data);
    let mut out = Findings::new();
    let n = 2 + usize::from(b.u8() % 5);
    let mats = pose_sequence(&mut b, n);
    let options = if b.bool() {
        MotionOptions::default()
    } else {
        MotionOptions::algorithm1()
    };
    let Ok(m) = MotionSpline::from_matrices(&mats, None, &options) else {
        return out;
    };
    let points: Vec<[f64; 3]> = (0..usize::from(b.u8() % 4))
        .map(|_| match b.u8() % 8 {
            0 => [b.f64(), b.nice(), b.nice()],
            _ => [b.nice(), b.nice(), b.nice()],
        })
        .collect();
    let boundary = |v: u8| {
        if v.is_multiple_of(4) {
            Boundary::OwnSpeed
        } else {
            Boundary::Rest
        }
    };
    let limits = RetimeLimits {
        angular_speed: some_limit(&mut b),
        angular_acceleration: some_limit(&mut b),
        speed: some_limit(&mut b),
        acceleration: some_limit(&mut b),
        points: &points,
        start: boundary(b.u8()),
        end: boundary(b.u8()),
        cells_per_piece: match b.u8() % 8 {
            0 => usize::from(b.u8()),
            1 => usize::from(b.u8() % 4),
            2 => 5000,
            _ => 0,
        },
    };
    let threads = b.u8().is_multiple_of(4);
    if std::env::var_os("FUZZ_DUMP").is_some() {
        eprintln!("matrices: {mats:?}\noptions: {options:?}\nlimits: {limits:?}");
    }
    let rr = retime(m.as_motion(), &limits);
    let Ok(r) = rr else {
        return out;
    };
    if threads {
        match study_core::retime_on_threads(m.as_motion(), &limits, 2) {
            Ok(t) if t.knots() == r.knots() => {}
            Ok(_) => out.push("retime_on_threads gives another law than retime".into()),
            Err(e) => out.push(format!(
                "retime_on_threads fails ({e}) where retime does not"
            )),
        }
    }
    let duration = r.duration();
    if !(duration.is_finite() && duration > 0.0) {
        out.push(format!("duration {duration}"));
        return out;
    }
    // The poses in order: the knots' times increase.
    let mut last = f64::NEG_INFINITY;
    for t0 in m.segments().iter().flat_map(|s| s.knots()) {
        match r.time_of(t0) {
            Ok(tau) if tau >= last && tau <= duration => last = tau,
            other => out.push(format!("time of t = {t0}: {other:?} after {last}")),
        }
    }
    let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    for (tau, boundary) in [(0.0, limits.start), (duration, limits.end)] {
        if boundary == Boundary::Rest {
            match r.twist(tau) {
                Ok(t) if t.angular.iter().chain(&t.linear).all(|v| *v == 0.0) => {}
                other => out.push(format!("at rest at τ = {tau}: {other:?}")),
            }
        }
    }
    // The bounds' claims, where the input is well-scaled (elsewhere the rounding of the
    // sampling itself may exceed 1e-9 relative).
    let given = [
        limits.angular_speed,
        limits.angular_acceleration,
        limits.speed,
        limits.acceleration,
    ];
    let scaled = given.iter().flatten().all(|l| (1e-4..=1e4).contains(l))
        && points.iter().flatten().all(|v| v.abs() <= 8.0)
        && mats.iter().all(|p| (0..3).all(|i| p[i][3].abs() <= 1e4));
    if !scaled {
        return out;
    }
    let lim = given.map(|l| l.unwrap_or(f64::INFINITY));
    let xs: &[[f64; 3]] = if points.is_empty() {
        &[[0.0; 3]]
    } else {
        &points
    };
    let knots = r.knots();
    let mut certs = Vec::with_capacity(knots.len() - 1);
    for cell in 0..knots.len() - 1 {
        match r.certified_ratios(&limits, cell) {
            Ok(c) => {
                if c.iter().any(|c| !(*c <= 1.0 + 1e-9)) {
                    out.push(format!("cell {cell}: certified ratios {c:?} above 1"));
                }
                certs.push(c);
            }
            Err(e) => {
                out.push(format!("certified_ratios of cell {cell}: {e}"));
                return out;
            }
        }
    }
    let ratios = |tau: f64, out: &mut Findings| -> [f64; 4] {
        let mut q = [0.0f64; 4];
        for x in xs {
            let Ok(k) = r.kinematics(tau, *x) else {
                out.push(format!("kinematics at τ = {tau} fails"));
                continue;
            };
            let v = [
                k.angular_velocity,
                k.angular_acceleration,
                k.velocity,
                k.acceleration,
            ];
            for j in 0..4 {
                q[j] = q[j].max(norm(v[j]) / lim[j]);
            }
        }
        q
    };
    // A sample above the certified bound by more than 1e-7 of the limit, or above the limit
    // by more than 1e-9 of it (issue 14's tolerance). (A quantity of rounding size, 1e-9 of
    // its limit where a point near a fixed centre hardly moves, is evaluated differently by
    // the certificate and by `kinematics`: the rounding of `P''` of a distant origin.)
    let above = |q: f64, c: f64| q > c * (1.0 + 1e-9) + 1e-7 || q > 1.0 + 1e-9;
    for (cell, cert) in certs.iter().enumerate() {
        let (a, z) = (knots[cell].time(), knots[cell + 1].time());
        // Inside the cell (at a knot the path's second derivative may jump, a C¹ joint, and
        // the evaluation there takes one side: the knots are checked below).
        for i in 1..16 {
            let tau = a + (z - a) * f64::from(i) / 16.0;
            let q = ratios(tau, &mut out);
            for j in 0..4 {
                if above(q[j], cert[j]) {
                    out.push(format!(
                        "cell {cell}, τ = {tau}, quantity {j}: sampled ratio {} above the \
                         certified {}",
                        q[j], cert[j]
                    ));
                }
            }
        }
    }
    for (k, knot) in knots.iter().enumerate() {
        let q = ratios(knot.time(), &mut out);
        let sides = [k.checked_sub(1), (k < certs.len()).then_some(k)];
        for j in 0..4 {
            let c = sides
                .iter()
                .flatten()
                .map(|c| certs[*c][j])
                .fold(0.0, f64::max);
            if above(q[j], c) {
                out.push(format!(
                    "knot {k}, quantity {j}: sampled ratio {} above the certified {c} of its cells",
                    q[j]
                ));
            }
        }
    }
    out
}
