//! Tests of [`super`]: the bounds of the path's derivatives against its jets.

use super::super::taylor::taylor_path_bounds;
use super::*;

/// `N / |p|²` is the angular velocity of the jets (the spatial one of eq. (7)), and the
/// bounds of the path's derivatives hold at points (first and second derivatives, against
/// the jets).
#[test]
fn omega_numerator_and_bounds_match_the_jets() {
    let (b, span, polys, x) = test_piece();
    let pb = leibniz_path_bounds(&polys, 0.2, 0.6, span, &[x], true).unwrap();
    let pt = taylor_path_bounds(&polys, 0.2, 0.6, span, &[x], true).unwrap();
    for i in 0..=20 {
        let s = 0.2 + 0.4 * i as f64 / 20.0;
        let [c, dc, _] = jet::bezier_jet(&b, s, 1.0);
        let j = jet_at(&b, span, s).unwrap();
        let n = omega_numerator(&c[..4], &dc[..4]);
        let d = c[..4].iter().map(|v| v * v).sum::<f64>();
        for k in 0..3 {
            assert!((n[k] / d / span - j.w[k]).abs() < 1e-12, "{n:?} {:?}", j.w);
        }
        let nrm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        assert!(nrm(j.w) <= pb.w[0] && nrm(j.dw) <= pb.w[1]);
        assert!(nrm(j.w) <= pt.w[0] && nrm(j.dw) <= pt.w[1]);
        for x in [x, [0.0; 3]] {
            let (d1, d2) = j.point(&x);
            assert!(nrm(d1) <= pb.x[1] && nrm(d2) <= pb.x[2]);
            assert!(nrm(d1) <= pt.x[1] && nrm(d2) <= pt.x[2]);
        }
    }
}

/// A cubic's numerators at their own degree 6 give the bounds of the same curve elevated
/// to a quartic (degree 8): both hold at the jets, the coarse ones within 1.5 times of each
/// other, the tight ones (which raise degree 6 to 8) the same to 1e-9 past the value.
#[test]
fn a_cubic_at_degree_six_bounds_as_its_elevation() {
    let cubic: [[f64; 8]; 4] = core::array::from_fn(|i| PIECE[i]);
    let quartic = crate::geometry::bezier::elevate_cubic(&cubic);
    let (mut p6, mut p8) = (PiecePolys::empty(), PiecePolys::empty());
    fill_piece_polys(&cubic, true, &mut p6);
    fill_piece_polys(&quartic, true, &mut p8);
    assert_eq!((p6.degree, p8.degree), (6, 8));
    let (span, x) = (0.7, [0.3, -0.2, 0.5]);
    let nrm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    for (s0, s1) in [(0.0, 1.0), (0.2, 0.6)] {
        let c6 = leibniz_path_bounds(&p6, s0, s1, span, &[x], true).unwrap();
        let c8 = leibniz_path_bounds(&p8, s0, s1, span, &[x], true).unwrap();
        let t6 = taylor_path_bounds(&p6, s0, s1, span, &[x], true).unwrap();
        let t8 = taylor_path_bounds(&p8, s0, s1, span, &[x], true).unwrap();
        for (a, b) in
            c6.w.iter()
                .zip(c8.w.iter())
                .chain(c6.x.iter().zip(c8.x.iter()))
        {
            assert!(*a <= 1.5 * b && *b <= 1.5 * a, "{c6:?} {c8:?}");
        }
        let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.max(b);
        assert!(
            t6.w.iter().zip(t8.w.iter()).all(|(a, b)| same(*a, *b)),
            "{t6:?} {t8:?}"
        );
        assert!(
            t6.x[1..]
                .iter()
                .zip(t8.x[1..].iter())
                .all(|(a, b)| same(*a, *b)),
            "{t6:?} {t8:?}"
        );
        for i in 0..=20 {
            let s = s0 + (s1 - s0) * i as f64 / 20.0;
            let j = jet_at(&quartic, span, s).unwrap();
            let (d1, d2) = j.point(&x);
            for pb in [&c6, &t6] {
                assert!(nrm(j.w) <= pb.w[0] && nrm(j.dw) <= pb.w[1]);
                assert!(nrm(d1) <= pb.x[1] && nrm(d2) <= pb.x[2]);
            }
        }
    }
}
