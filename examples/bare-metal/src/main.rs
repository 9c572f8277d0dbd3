//! Study-core on bare metal: a `#![no_std]`, `#![no_main]` program for a Cortex-M4F
//! (`thumbv7em-none-eabihf`) with **no global allocator**. It builds the C¹ spline motion
//! through the shipped UR5e poses in f32 into a fixed array of segments and evaluates it.
//!
//! If anything in the core needed `std` or an allocator, this would not link.
//! Build: `cargo build --release --target thumbv7em-none-eabihf`
//! (in `examples/bare-metal`).
#![no_std]
#![no_main]

use core::panic::PanicInfo;
use study_core::{Displacement, MotionCurve, MotionOptions, Segment, build_motion_into};

/// The flange poses of `tests/data/poses.json` (UR5e pick-and-place), `[[R, p], [0, 0, 0, 1]]`.
static POSES: [[[f32; 4]; 4]; 9] = [
    [
        [-6.123233995736766e-17, 1.0, 0.0, -0.4919],
        [1.0, 6.123233995736765e-17, -1.2246467991473532e-16, -0.13329999999999997],
        [-1.2246467991473532e-16, 0.0, -1.0, 0.4879],
        [0.0, 0.0, 0.0, 1.0],
    ],
    [
        [0.6997694893241122, 0.7090728026157186, -0.08682408883346525, -0.43222236363518485],
        [0.6943982188908482, -0.703701532182454, -0.15038373318043538, 0.07565115646223423],
        [-0.16773125949652073, 0.04494345552754777, -0.9848077530122079, 0.41485162754920235],
        [0.0, 0.0, 0.0, 1.0],
    ],
    [
        [-0.3101496249449146, 0.9409526923807818, 0.13570276654470464, -0.45666333548835647],
        [0.9495160720441571, 0.3136800016138431, -0.004907699804855296, 0.2434897214531621],
        [-0.04718515737352108, 0.12732983660123506, -0.9907374393020275, 0.24979833682837344],
        [0.0, 0.0, 0.0, 1.0],
    ],
    [
        [0.26092383421442655, 0.9627949797371498, -0.07031770567775687, -0.4037153424165622],
        [0.8994134363571791, -0.26891397499687997, -0.34458778932450246, 0.003588482876811773],
        [-0.35067680738681983, 0.026666477913638173, -0.9361168066628591, 0.539196629958262],
        [0.0, 0.0, 0.0, 1.0],
    ],
    [
        [0.8280611946240671, 0.5309142197441765, 0.18012426052921143, -0.3481455362989083],
        [0.4833747441271743, -0.8388519133024102, 0.2503524002059388, -0.25016417339843744],
        [0.2840132297935285, -0.12023958924712815, -0.9512512425641977, 0.5668426936220852],
        [0.0, 0.0, 0.0, 1.0],
    ],
    [
        [-0.5901374785806425, 0.8043813280093159, 0.06861804080889314, -0.1209801317823609],
        [0.7396765667336859, 0.5727998900503889, -0.35324051662193245, -0.4501222205057077],
        [-0.3234444820978539, -0.15770531097027674, -0.9330127018922194, 0.479737006412813],
        [0.0, 0.0, 0.0, 1.0],
    ],
    [
        [0.9973634240217184, 0.03504950111591848, -0.06354315773707975, -0.1362418390944238],
        [0.03221023622411279, -0.9984599239339248, -0.045169469559075345, -0.5327658453246841],
        [-0.06502846381440236, 0.043003636699546766, -0.9969563611936846, 0.2632180937834699],
        [0.0, 0.0, 0.0, 1.0],
    ],
    [
        [0.2498396590537948, 0.9599934974131796, -0.1264619693358247, -0.13579127458415263],
        [0.9143026834424697, -0.190890220578883, 0.3572275559601257, -0.2761304657290095],
        [0.31879577759716793, -0.20487412870286204, -0.9254165783983235, 0.581209223881346],
        [0.0, 0.0, 0.0, 1.0],
    ],
    [
        [-0.08705036350124203, 0.9961854786023132, 0.006060234003882104, -0.41103671716879864],
        [0.9955970626873802, 0.08720802907046188, -0.034369294928847154, -0.2113628432812999],
        [-0.034766693581102015, 0.0030416915566257073, -0.9993908270190958, 0.5878522498070986],
        [0.0, 0.0, 0.0, 1.0],
    ],
];

/// Their time stamps in seconds.
static PARAMS: [f32; 9] = [0.0, 0.9, 1.6, 2.4, 3.5, 4.6, 5.3, 6.1, 7.4];

/// Build the motion and return the largest interpolation error at the knots (or -1 on
/// error): everything on the stack, nothing allocated.
#[inline(never)]
pub fn run() -> f32 {
    let mut poses = [Displacement::<f32>::identity(); 9];
    for (i, m) in POSES.iter().enumerate() {
        match Displacement::from_matrix_with_tolerance(m, 1e-5, i) {
            Ok(p) => poses[i] = p,
            Err(_) => return -1.0,
        }
    }
    let mut storage = [Segment::<f32>::placeholder(); 4];
    let motion = match build_motion_into(&poses, &PARAMS, &MotionOptions::default(), &mut storage) {
        Ok(m) => m,
        Err(_) => return -1.0,
    };
    let mut worst = 0.0f32;
    for (t, m) in PARAMS.iter().zip(POSES.iter()) {
        if let Ok(got) = motion.matrix(*t) {
            for r in 0..3 {
                for c in 0..4 {
                    let d = got[r][c] - m[r][c];
                    worst = worst.max(if d < 0.0 { -d } else { d });
                }
            }
        }
    }
    // A control cycle: 100 poses along the motion.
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

/// The reset entry point.
#[unsafe(no_mangle)]
pub extern "C" fn _start() -> ! {
    let worst = run();
    core::hint::black_box(worst);
    loop {
        core::hint::spin_loop();
    }
}

#[panic_handler]
fn panic(_: &PanicInfo) -> ! {
    loop {
        core::hint::spin_loop();
    }
}
