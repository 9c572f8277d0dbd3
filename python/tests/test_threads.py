"""One MotionSpline shared by several threads gives the single-threaded results, and batch
evaluation releases the GIL."""

from __future__ import annotations

import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from conftest import pose

import study_kinematics as sk


def motion() -> sk.MotionSpline:
    P = np.array([pose(np.array([0.2, 0.3, 0.4]) * i, np.array([i, 0.5 * np.sin(i), 0.1 * i * i])) for i in range(9)])
    return sk.MotionSpline(P, np.cumsum([0.0, 1.0, 0.7, 1.3, 1.0, 0.9, 1.1, 0.8, 1.2]))


def test_shared_spline_from_several_threads() -> None:
    m = motion()
    t0, t1 = m.parameter_range
    rng = np.random.default_rng(0)
    jobs = [rng.uniform(t0, t1, size=20_000) for _ in range(16)]
    X = rng.normal(size=(3, 3))

    def work(ts: np.ndarray) -> tuple[np.ndarray, ...]:
        return (m.matrices(ts), m.study(ts), m.twists(ts), m.twists(ts, frame="body"), m.points(ts, X))

    single = [work(ts) for ts in jobs]
    with ThreadPoolExecutor(max_workers=4) as pool:
        threaded = list(pool.map(work, jobs))
    for a, b in zip(single, threaded):
        for x, y in zip(a, b):
            np.testing.assert_array_equal(x, y)


def test_building_splines_from_several_threads() -> None:
    def build(k: int) -> np.ndarray:
        P = np.array([pose(np.array([0.2, 0.3, 0.4 + 0.01 * k]) * i, np.array([i, 0.5 * np.sin(i), 0.1 * i * i])) for i in range(7)])
        return sk.MotionSpline(P).matrices(np.linspace(0, 6, 101))

    single = [build(k) for k in range(8)]
    with ThreadPoolExecutor(max_workers=4) as pool:
        threaded = list(pool.map(build, range(8)))
    for a, b in zip(single, threaded):
        np.testing.assert_array_equal(a, b)


def test_batch_evaluation_releases_the_gil() -> None:
    """While one thread is inside a long evaluation, another thread runs Python code."""
    m = motion()
    t0, t1 = m.parameter_range
    ts = np.linspace(t0, t1, 200_000)
    m.matrices(ts[:1000])  # warm up
    window: list[float] = []
    done = threading.Event()
    ticks: list[float] = []

    def worker() -> None:
        for _ in range(50):
            start = time.perf_counter()
            m.matrices(ts)
            m.twists(ts)
            end = time.perf_counter()
            window[:] = [start, end]
            if end - start > 0.02:
                break
        done.set()

    th = threading.Thread(target=worker)
    th.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
    th.join()
    start, end = window
    assert end - start > 0.02
    # With the GIL held, this thread could not have run during the call: there would be one
    # gap between its ticks about as long as the call (it may still run a few ms around it).
    inside = np.array([start] + [t for t in ticks if start < t < end] + [end])
    gap = float(np.max(np.diff(inside)))
    assert gap < 0.5 * (end - start), f"longest pause {gap:.4f} s of a {end - start:.4f} s call"


def test_long_batches_on_all_cores_equal_short_ones() -> None:
    """Batches of 65,536 parameters and more are split over the cores; the numbers are those of
    short batches (which run on one thread), bit for bit, and errors name the same index."""
    m = motion()
    t0, t1 = m.parameter_range
    ts = np.random.default_rng(3).uniform(t0, t1, size=140_000)
    X = np.array([[0.1, 0.0, 0.2], [0.0, 0.4, 0.0]])
    parts = np.array_split(ts, 4)  # 35,000 each: one thread
    for f in (m.matrices, m.study, m.twists, lambda t: m.twists(t, frame="body"), lambda t: m.points(t, X)):
        np.testing.assert_array_equal(f(ts), np.concatenate([f(p) for p in parts]))
    bad = ts.copy()
    bad[100_001] = t1 + 1.0
    bad[120_000] = np.nan
    for f in (m.matrices, m.study, m.twists, lambda t: m.points(t, X)):
        try:
            f(bad)
        except sk.ParameterError as e:
            assert e.index == 100_001, e
        else:
            raise AssertionError("out of range not reported")
