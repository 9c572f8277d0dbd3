use study_benches::{SEED, poses};
use study_core::{MotionOptions, MotionSpline};
fn main() {
    let which = std::env::args().nth(1).unwrap_or_default();
    let o = if which == "qb" {
        MotionOptions::<f64>::algorithm1()
    } else {
        MotionOptions::default()
    };
    let o = if std::env::var_os("NOGATE").is_some() { o.with_max_speed_ratio(None) } else { o };
    let p = poses::<f64>(100001, SEED);
    for _ in 0..10 {
        std::hint::black_box(MotionSpline::new(&p, None, &o).unwrap());
    }
}
