"""Large batch results are written straight into an array that numpy allocated, small ones are
built in Rust and handed over (crates/study-py/src/convert.rs, ``write_result``): both ways
give the same numbers, shapes and errors; ``out=`` writes into the caller's array."""

from __future__ import annotations

import numpy as np
import pytest
import study_kinematics as sk

# More numbers than the binding's SMALL_RESULT (2**14) for every result kind below.
N = 6_000


def _motion() -> sk.MotionSpline:
    rng = np.random.default_rng(3)
    poses = []
    for k in range(9):
        a = 0.2 * k
        c, s = np.cos(a), np.sin(a)
        m = np.eye(4)
        m[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
        m[:3, 3] = [0.1 * k, 0.05 * k * k, 0.02 * k] + 0.01 * rng.normal(size=3)
        poses.append(m)
    return sk.MotionSpline(np.array(poses))


def test_large_and_small_results_agree() -> None:
    m = _motion()
    ts = np.linspace(*m.parameter_range, N)
    X = np.array([[0.1, 0.2, 0.3], [1.0, -1.0, 0.5]])
    for big, small in (
        (m.matrices(ts), np.concatenate([m.matrices(c) for c in np.array_split(ts, 60)])),
        (m.study(ts), np.concatenate([m.study(c) for c in np.array_split(ts, 60)])),
        (m.points(ts, X), np.concatenate([m.points(c, X) for c in np.array_split(ts, 60)])),
    ):
        assert big.dtype == np.float64 and big.flags.c_contiguous and big.flags.writeable
        assert big.shape == small.shape
        assert np.array_equal(big, small)
    assert m.matrices(ts.reshape(20, -1)).shape == (20, N // 20, 4, 4)
    seg = m.segments[0]
    lo, hi = seg.params[0], seg.params[-1]
    u = np.linspace(lo, hi, N)
    pieces = [seg.matrices(c) for c in np.array_split(u, 60)]
    assert np.array_equal(seg.matrices(u), np.concatenate(pieces))


def test_large_results_report_the_bad_parameter() -> None:
    m = _motion()
    ts = np.linspace(*m.parameter_range, N)
    ts[4321] = np.nan
    with pytest.raises(sk.ParameterError) as e:
        m.matrices(ts)
    assert e.value.index == 4321


def test_out_is_written_in_place_and_returned() -> None:
    m = _motion()
    X = np.array([[0.1, 0.2, 0.3], [1.0, -1.0, 0.5]])
    for n in (3, N):  # a small and a large result
        ts = np.linspace(*m.parameter_range, n)
        for f, shape, extra in (
            (m.matrices, (n, 4, 4), ()),
            (m.study, (n, 8), ()),
            (m.points, (n, 2, 3), (X,)),
        ):
            buf = np.full(shape, np.nan)
            got = f(ts, *extra, out=buf)
            assert got is buf
            assert np.array_equal(buf, f(ts, *extra))
            assert np.array_equal(f(ts, *extra, out=None), buf)
    scalar = np.empty((4, 4))
    assert m.matrices(0.5, out=scalar) is scalar
    assert np.array_equal(scalar, m.matrices(0.5))


def test_bad_out_is_an_error_not_a_crash() -> None:
    m = _motion()
    ts = np.linspace(*m.parameter_range, 10)
    with pytest.raises(ValueError, match=r"out of shape \(10, 4, 4\), got \(9, 4, 4\)"):
        m.matrices(ts, out=np.empty((9, 4, 4)))
    with pytest.raises(TypeError, match="float64"):
        m.matrices(ts, out=np.empty((10, 4, 4), dtype=np.float32))
    with pytest.raises(TypeError, match="float64"):
        m.matrices(ts, out=[[0.0] * 4] * 4)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="C-contiguous"):
        m.matrices(ts, out=np.empty((10, 4, 8))[:, :, ::2])
    ro = np.empty((10, 4, 4))
    ro.setflags(write=False)
    with pytest.raises(ValueError, match="writeable"):
        m.matrices(ts, out=ro)
    bad = ts.copy()
    bad[7] = 1e9
    with pytest.raises(sk.ParameterError) as e:
        m.matrices(bad, out=np.empty((10, 4, 4)))
    assert e.value.index == 7
