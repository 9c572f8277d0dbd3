//! Study-core on bare metal: a `#![no_std]`, `#![no_main]` program for a Cortex-M4F
//! (`thumbv7em-none-eabihf`) with **no global allocator**. It builds two motions through the
//! shipped UR5e poses in f32 into fixed arrays, the default cubic one (rest to rest, with its
//! working storage on the stack) and the paper's C¹ Algorithm 1, evaluates them, and evaluates
//! a cubic motion generated on a desktop.
//!
//! If anything in the core needed `std` or an allocator, this would not link.
//! Build: `cargo build --release --target thumbv7em-none-eabihf`
//! (in `examples/bare-metal`). Run on QEMU's Cortex-M4F board, with the feature `qemu`
//! (vector table, FPU, semihosting): `scripts/run-bare-metal.sh`.
#![no_std]
#![no_main]
// The poses are copied digit for digit from the f64 data file.
#![allow(clippy::excessive_precision)]

#[rustfmt::skip]
mod motion_data;

use core::panic::PanicInfo;
use study_core::{
    CubicNode, Displacement, End, ImageKind, Motion, MotionCurve, MotionOptions, Segment,
    build_motion_into,
};

/// The flange poses of `tests/data/poses.json` (a UR5e six-joint sweep), `[[R, p], [0, 0, 0, 1]]`.
static POSES: [[[f32; 4]; 4]; 9] = [
    [
        [-6.123233995736766e-17, 1.0, 0.0, -0.4919],
        [
            1.0,
            6.123233995736765e-17,
            -1.2246467991473532e-16,
            -0.13329999999999997,
        ],
        [-1.2246467991473532e-16, 0.0, -1.0, 0.4879],
        [0.0, 0.0, 0.0, 1.0],
    ],
    [
        [
            -0.11877013817669405,
            0.9661933383881275,
            -0.22883200635377615,
            -0.46909491271749787,
        ],
        [
            0.9906224868348802,
            0.09963044793636423,
            -0.09349257949739488,
            -0.22336353193321337,
        ],
        [
            -0.06753327220390168,
            -0.237790257786994,
            -0.9689659697053497,
            0.5763994700388788,
        ],
        [0.0, 0.0, 0.0, 1.0],
    ],
    [
        [
            -0.26857517102832235,
            0.874656571804002,
            -0.4035384230865485,
            -0.4041090267194442,
        ],
        [
            0.9430936111105197,
            0.15349499110517617,
            -0.2949808949544727,
            -0.30368980428379966,
        ],
        [
            -0.19606585166628893,
            -0.45979905296302287,
            -0.8661079682722473,
            0.6766765479474347,
        ],
        [0.0, 0.0, 0.0, 1.0],
    ],
    [
        [
            -0.44372406479298043,
            0.7480153453227897,
            -0.4935402693653505,
            -0.31086305035605855,
        ],
        [
            0.8349976662594665,
            0.1451185942643415,
            -0.5307725416221017,
            -0.3503402906465171,
        ],
        [
            -0.3254041359061671,
            -0.6476215227741966,
            -0.6889836801948153,
            0.7838585182258871,
        ],
        [0.0, 0.0, 0.0, 1.0],
    ],
    [
        [
            -0.6197869247804755,
            0.6429749700016008,
            -0.4499415026674041,
            -0.18383539047283326,
        ],
        [
            0.6340744722380567,
            0.07246806197046665,
            -0.7698687833977129,
            -0.34245161853258943,
        ],
        [
            -0.46239996921192694,
            -0.7624510265883869,
            -0.45260877203952193,
            0.8918670526761068,
        ],
        [0.0, 0.0, 0.0, 1.0],
    ],
    [
        [
            -0.7671348615149002,
            0.5684898219681267,
            -0.2971925748856497,
            -0.022911806929828134,
        ],
        [
            0.33821352442332514,
            -0.035229149887133215,
            -0.940409761165516,
            -0.26701523641271596,
        ],
        [
            -0.5450832194680624,
            -0.8219356600834871,
            -0.1652454372666752,
            0.9906092761461938,
        ],
        [0.0, 0.0, 0.0, 1.0],
    ],
    [
        [
            -0.8485685047271077,
            0.5267682677143712,
            -0.04946397592593487,
            0.14288537558317801,
        ],
        [
            0.00023576690457451782,
            -0.09311308010822206,
            -0.9956555120757011,
            -0.13799638184853089,
        ],
        [
            -0.5290854724892451,
            -0.8448935710738724,
            0.07888863263406232,
            1.0441142628149,
        ],
        [0.0, 0.0, 0.0, 1.0],
    ],
    [
        [
            -0.8448234525002779,
            0.47570521174797503,
            0.24490382933168828,
            0.30576415075914937,
        ],
        [
            -0.3346352998694403,
            -0.11262739275243644,
            -0.9355930132718383,
            0.027313147558493525,
        ],
        [
            -0.41748359271569013,
            -0.8723643859750365,
            0.25433801897395747,
            1.0411489491035066,
        ],
        [0.0, 0.0, 0.0, 1.0],
    ],
    [
        [
            -0.7546965297489003,
            0.3540770646510828,
            0.5523247054704689,
            0.4619957271673642,
        ],
        [
            -0.6110743030274698,
            -0.07295283777521777,
            -0.7882043387599658,
            0.22589576138544698,
        ],
        [
            -0.23879142397594444,
            -0.9323665136353921,
            0.27142464900396407,
            0.9544491719048434,
        ],
        [0.0, 0.0, 0.0, 1.0],
    ],
];

/// Their time stamps in seconds.
static PARAMS: [f32; 9] = [0.0, 0.6, 1.3, 1.9, 2.6, 3.4, 4.0, 4.7, 5.5];

/// Build both motions and return the larger of their interpolation errors at the knots (or
/// -1 on error): everything on the stack, nothing allocated.
#[inline(never)]
pub fn run() -> f32 {
    let mut poses = [Displacement::<f32>::identity(); 9];
    for (i, m) in POSES.iter().enumerate() {
        match Displacement::from_matrix_with_tolerance(m, 1e-5, i) {
            Ok(p) => poses[i] = p,
            Err(_) => return -1.0,
        }
    }
    // The cubic: one segment per interval and one node of working storage per pose.
    let mut storage = [Segment::<f32>::placeholder(); 8];
    let mut scratch = [CubicNode::<f32>::placeholder(); 9];
    let options = MotionOptions::cubic_with_ends(End::Rest);
    let cubic = match build_motion_into(&poses, &PARAMS, &options, &mut storage, &mut scratch) {
        Ok(m) => evaluate(&m),
        Err(_) => return -1.0,
    };
    // The paper's construction: one segment per two intervals, no working storage.
    let mut storage = [Segment::<f32>::placeholder(); 4];
    let options = MotionOptions::algorithm1();
    let qb = match build_motion_into(&poses, &PARAMS, &options, &mut storage, &mut []) {
        Ok(m) => evaluate(&m),
        Err(_) => return -1.0,
    };
    if cubic < 0.0 || qb < 0.0 {
        -1.0
    } else {
        cubic.max(qb)
    }
}

/// The largest error of `motion` at the poses, after a control cycle of 100 poses along it
/// (-1 on error).
fn evaluate(motion: &Motion<'_, f32>) -> f32 {
    let mut worst = 0.0f32;
    for (t, m) in PARAMS.iter().zip(POSES.iter()) {
        if let Ok(got) = motion.matrix(*t) {
            for r in 0..3 {
                for c in 0..4 {
                    let d = got[r][c] - m[r][c];
                    worst = worst.max(if d < 0.0 { -d } else { d });
                }
            }
        } else {
            return -1.0;
        }
    }
    let (t0, tn) = motion.parameter_range();
    let mut ts = [0.0f32; 100];
    for (k, t) in ts.iter_mut().enumerate() {
        *t = t0 + (tn - t0) * k as f32 / 99.0;
    }
    let mut out = [[[0.0f32; 4]; 4]; 100];
    if motion.matrices_into(&ts, &mut out).is_err() {
        return -1.0;
    }
    core::hint::black_box(&out);
    worst
}

/// Evaluate the motion generated on a desktop (`motion_data.rs`, flat f32 segments)
/// without constructing anything: the largest error at the knots, or -1 on error.
#[inline(never)]
pub fn run_stored() -> f32 {
    let mut segments = [Segment::<f32>::placeholder(); motion_data::SEGMENTS.len()];
    for (s, flat) in segments.iter_mut().zip(motion_data::SEGMENTS.iter()) {
        match Segment::from_flat(flat) {
            Ok(seg) => *s = seg,
            Err(_) => return -1.0,
        }
    }
    let motion = Motion::from_segments(&segments, ImageKind::Study);
    let mut worst = 0.0f32;
    for (t, m) in PARAMS.iter().zip(POSES.iter()) {
        match motion.matrix(*t) {
            Ok(got) => {
                for r in 0..3 {
                    for c in 0..4 {
                        let d = got[r][c] - m[r][c];
                        worst = worst.max(if d < 0.0 { -d } else { d });
                    }
                }
            }
            Err(_) => return -1.0,
        }
    }
    worst
}

/// The reset entry point. It touches no floating-point register itself (with the feature
/// `qemu` the FPU is off until `qemu::enable_fpu`).
#[unsafe(no_mangle)]
pub extern "C" fn _start() -> ! {
    #[cfg(feature = "qemu")]
    qemu::enable_fpu();
    main_loop()
}

/// The reset vector, for the vector table of `qemu.x`.
#[cfg(feature = "qemu")]
#[unsafe(link_section = ".vector_table.reset_vector")]
#[used]
static RESET_VECTOR: extern "C" fn() -> ! = _start;

#[inline(never)]
fn main_loop() -> ! {
    let worst = run();
    let stored = run_stored();
    #[cfg(feature = "qemu")]
    qemu::report(worst, stored);
    #[cfg(not(feature = "qemu"))]
    {
        core::hint::black_box((worst, stored));
        loop {
            core::hint::spin_loop();
        }
    }
}

/// What runs on QEMU's Cortex-M4F (mps2-an386) needs beyond the library: the FPU switched
/// on, and semihosting to print the results and end the run with an exit status.
#[cfg(feature = "qemu")]
mod qemu {
    use core::arch::asm;
    use core::fmt::Write;

    /// Full access to coprocessors 10 and 11 (the FPU) in CPACR; the FPU is off after reset.
    pub fn enable_fpu() {
        const CPACR: *mut u32 = 0xE000_ED88 as *mut u32;
        // SAFETY: CPACR is a valid, aligned system register on every Cortex-M4F.
        unsafe {
            CPACR.write_volatile(CPACR.read_volatile() | (0xF << 20));
            asm!("dsb", "isb", options(nostack));
        }
    }

    /// An ARM semihosting call (`bkpt 0xAB`).
    fn call(op: usize, arg: usize) {
        // SAFETY: QEMU's `-semihosting` serves the call; `arg` is what `op` expects.
        unsafe { asm!("bkpt #0xAB", inout("r0") op => _, in("r1") arg, options(nostack)) };
    }

    /// Text for `SYS_WRITE0`, NUL-terminated.
    struct Line {
        bytes: [u8; 160],
        len: usize,
    }

    impl Write for Line {
        fn write_str(&mut self, s: &str) -> core::fmt::Result {
            let end = self.len + s.len();
            if end >= self.bytes.len() {
                return Err(core::fmt::Error);
            }
            self.bytes[self.len..end].copy_from_slice(s.as_bytes());
            self.len = end;
            Ok(())
        }
    }

    /// Print both errors and exit: status 0 if both motions reproduce the poses to 1e-5.
    pub fn report(worst: f32, stored: f32) -> ! {
        let ok = (0.0..1e-5).contains(&worst) && (0.0..1e-5).contains(&stored);
        let mut line = Line {
            bytes: [0; 160],
            len: 0,
        };
        let _ = writeln!(
            line,
            "study-core on Cortex-M4F: built motions (cubic, qb) {worst:e}, stored cubic motion \
             {stored:e} (largest error at the poses, f32): {}",
            if ok { "ok" } else { "FAILED" }
        );
        line.bytes[line.len] = 0;
        const SYS_WRITE0: usize = 0x04;
        const SYS_EXIT: usize = 0x18;
        const APPLICATION_EXIT: usize = 0x2_0026;
        const RUN_TIME_ERROR: usize = 0x2_0023;
        call(SYS_WRITE0, line.bytes.as_ptr() as usize);
        call(SYS_EXIT, if ok { APPLICATION_EXIT } else { RUN_TIME_ERROR });
        loop {
            core::hint::spin_loop();
        }
    }
}

#[panic_handler]
fn panic(_: &PanicInfo) -> ! {
    loop {
        core::hint::spin_loop();
    }
}
