//! Data shared by the test binaries.

use study_core::{Displacement, Real};

/// A rifled path: each step spins 0.25-0.3 rad about the direction of travel and moves
/// 5 cm along it (positive pitch throughout, so Algorithm 1 builds a tame motion).
pub fn rifled_poses<T: Real>(n: usize) -> Vec<Displacement<T>> {
    let mut pose = Displacement::identity();
    (0..n)
        .map(|i| {
            let s = i as f64;
            let current = pose;
            let step = Displacement::from_axis_angle(
                [
                    T::ONE,
                    T::from_f64(0.1 * s.sin()),
                    T::from_f64(0.1 * s.cos()),
                ],
                T::from_f64(0.25 + 0.05 * (0.7 * s).sin()),
                [T::from_f64(0.05), T::ZERO, T::ZERO],
            )
            .unwrap();
            pose = pose * step;
            current
        })
        .collect()
}
