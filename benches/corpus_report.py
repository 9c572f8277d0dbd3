#!/usr/bin/env python3
"""Both constructions and scipy over the realistic corpus (issue 11), as markdown tables.

For every case of tests/data/corpus (scripts/make_corpus.py) it builds

- ours, ``method="cubic"`` (the default: C² cubic spline of the aligned Study points, eq. (7));
- ours, ``method="qb"`` (the paper's Algorithm 1, default quality limit; where that rejects
  the data with ``MotionSwings`` the table also gives what the motion would be without the
  limit, ``max_speed_ratio=None``, in parentheses);
- scipy, ``RotationSpline`` of the rotations + ``CubicSpline`` of the positions;

and reports: built or the error, the largest interpolation error at the poses (relative to the
data's size), the peak angular and linear speeds over the largest chord rates (64 samples per
interval), the frame-invariance error under random frames ``F``, ``G``, and the jump of the
acceleration at the knots (relative to its scale). The measures are those of
python/tests/corpus_metrics.py, which python/tests/test_corpus.py asserts on. Then the
keyframe prediction on the real trajectories of tests/data/real (motion-capture ground
truth thinned to keyframes).

    .venv/bin/python benches/corpus_report.py            # print the tables
    .venv/bin/python benches/corpus_report.py --write    # and put them in BENCHMARKS.md

``--write`` replaces what stands between ``<!-- corpus:begin -->`` and ``<!-- corpus:end -->``
in BENCHMARKS.md (the section "Realistic corpus", added at the end of the file the first time)
and touches nothing else there.
"""

from __future__ import annotations

import argparse
import importlib.util
import math
import platform
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

REPO = Path(__file__).resolve().parents[1]
BENCHMARKS = REPO / "BENCHMARKS.md"
BEGIN, END = "<!-- corpus:begin -->", "<!-- corpus:end -->"
SECTION = "## Realistic corpus"

sys.path.insert(0, str(REPO / "python" / "tests"))
import corpus_metrics as cm  # noqa: E402  (python/tests/corpus_metrics.py)


def _generator() -> Any:
    spec = importlib.util.spec_from_file_location("make_corpus", REPO / "scripts" / "make_corpus.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("make_corpus", module)
    spec.loader.exec_module(module)
    return module


make_corpus = _generator()


def _build(make: Callable[[], Any]) -> tuple[Any, str]:
    """``(motion, "built")`` or ``(None, error kind)``."""
    import study_kinematics as sk

    try:
        return make(), "built"
    except sk.StudyError as e:
        return None, str(e.kind or type(e).__name__)


def measure(rec: dict[str, Any]) -> dict[str, Any]:
    """Every number of one case's rows."""
    import study_kinematics as sk

    t, T = rec["times"], rec["poses"]
    long = rec["kind"] == "long"
    scale = cm.size(T)
    ts_fi = np.linspace(t[0], t[-1], 997) if long else cm.dense(t, 8)
    out: dict[str, Any] = {"name": rec["name"], "kind": rec["kind"], "n": len(t)}

    def motion_row(key: str, m: Any, build: Callable[[np.ndarray, np.ndarray], Any] | None) -> None:
        out[f"{key}_interp"] = cm.pose_error(m.matrices(t), T, scale)
        if long:  # construction and a sparse check only
            out[f"{key}_w"] = out[f"{key}_v"] = out[f"{key}_jump"] = math.nan
        else:
            out[f"{key}_w"], out[f"{key}_v"] = cm.speed_ratios(m, T, t)
            out[f"{key}_jump"] = cm.acceleration_jump(m, t)
        if build is not None:
            out[f"{key}_fi"] = cm.frame_invariance_error(build, T, t, ts_fi, seed=1)

    started = time.perf_counter()
    cubic, out["cubic"] = _build(lambda: sk.MotionSpline(T, t, method="cubic"))
    out["cubic_seconds"] = time.perf_counter() - started
    if cubic is not None:
        motion_row("cubic", cubic, lambda P, s: sk.MotionSpline(P, s, method="cubic"))
    qb, out["qb"] = _build(lambda: sk.MotionSpline(T, t, method="qb"))
    if qb is not None:
        motion_row("qb", qb, None)
    elif out["qb"] == "MotionSwings":
        loopy, what = _build(lambda: sk.MotionSpline(T, t, method="qb", max_speed_ratio=None))
        if loopy is not None:
            motion_row("qb_unchecked", loopy, None)
        else:  # without the limit it fails another check
            out["qb"] = f"MotionSwings (unlimited: {what})"
    motion_row("scipy", cm.ScipyMotion(T, t), cm.ScipyMotion)
    return out


def real_rows() -> list[dict[str, Any]]:
    """Keyframe prediction on tests/data/real, ours (default) and scipy."""
    import study_kinematics as sk

    rows = []
    for filename, spacings in cm.REAL_KEYFRAMES.items():
        t, T = cm.load_tum(REPO / "tests" / "data" / "real" / filename)
        for every in spacings:
            ours = cm.keyframe_prediction(lambda P, s: sk.MotionSpline(P, s), t, T, every)
            theirs = cm.keyframe_prediction(cm.ScipyMotion, t, T, every)
            keys = np.arange(0, len(t), every)
            _, qb = _build(lambda: sk.MotionSpline(T[keys], t[keys], method="qb"))
            rate = (len(t) - 1) / (t[-1] - t[0]) / every
            rows.append({"file": filename, "every": every, "rate": rate, "ours": ours, "scipy": theirs, "qb": qb})
    return rows


def _e(x: Any) -> str:
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.0e}"


def _r(x: Any) -> str:
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else (f"{x:.2f}" if x < 100 else f"{x:,.0f}")


def _qb(row: dict[str, Any], key: str, fmt: Callable[[Any], str]) -> str:
    """A qb cell: its value, or the unchecked motion's in parentheses, or –."""
    if row["qb"] == "built":
        return fmt(row.get(f"qb_{key}"))
    if f"qb_unchecked_{key}" in row:
        return f"({fmt(row[f'qb_unchecked_{key}'])})"
    return "–"


def report(rows: Sequence[dict[str, Any]], real: Sequence[dict[str, Any]], seconds: float) -> str:
    import scipy

    import study_kinematics as sk

    lines: list[str] = []
    add = lines.append
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=REPO, capture_output=True, text=True).stdout.strip()
    add(
        f"Produced by `benches/corpus_report.py --write` ({seconds:.0f} s; study_kinematics "
        f"{sk.__version__}, scipy {scipy.__version__}, numpy {np.__version__}, Python "
        f"{platform.python_version()}; commit {commit or '?'}). The cases are the files of "
        "`tests/data/corpus` (`scripts/make_corpus.py`); `python/tests/test_corpus.py` asserts "
        "the targets of issue 11 on the same measures (`python/tests/corpus_metrics.py`)."
    )
    add("")
    add(
        "**cubic**: `MotionSpline(poses, t)`, the default (`method=\"cubic\"`, not-a-knot). "
        "**qb**: `method=\"qb\"`, the paper's Algorithm 1 with the default quality limit; where "
        "it refuses the data with `MotionSwings`, the numbers in parentheses are those of the "
        "motion it would give without the limit (`max_speed_ratio=None`). **scipy**: "
        "`RotationSpline` + `CubicSpline` of the positions."
    )
    add("")
    add("### Construction, interpolation, frame invariance")
    add("")
    add("| case | poses | cubic | qb | interpolation error: cubic / qb / scipy | frame invariance: cubic / scipy |")
    add("| --- | ---: | --- | --- | --- | --- |")
    for r in rows:
        add(
            f"| {r['name']} | {r['n']:,} | {r['cubic']} | {r['qb']} | "
            f"{_e(r.get('cubic_interp'))} / {_qb(r, 'interp', _e)} / {_e(r['scipy_interp'])} | "
            f"{_e(r.get('cubic_fi'))} / {_e(r['scipy_fi'])} |"
        )
    add("")
    add(
        "Errors are the largest matrix entry of the difference, translations divided by the "
        "data's size. Frame invariance: the motion through `F T_i G` against `F γ(t) G` for a "
        "random base frame `F` (translated by about the data's size) and tool frame `G` (about "
        "half of it), at 8 parameters per interval."
    )
    add("")
    add("### Speeds and smoothness")
    add("")
    add("| case | peak angular speed / chord: cubic / qb / scipy | peak linear speed / chord: cubic / qb / scipy | acceleration jump: cubic / qb / scipy |")
    add("| --- | --- | --- | --- |")
    for r in rows:
        if r["kind"] == "long":
            add(f"| {r['name']} | not sampled (construction and sparse checks only) | | |")
            continue
        add(
            f"| {r['name']} | {_r(r.get('cubic_w'))} / {_qb(r, 'w', _r)} / {_r(r['scipy_w'])} | "
            f"{_r(r.get('cubic_v'))} / {_qb(r, 'v', _r)} / {_r(r['scipy_v'])} | "
            f"{_e(r.get('cubic_jump'))} / {_qb(r, 'jump', _e)} / {_e(r['scipy_jump'])} |"
        )
    add("")
    add(
        "Peak speeds over 64 samples per interval, divided by the largest chord rate of the "
        "data (rotation angle / Δt, translation / Δt of an interval); linear speed is that of "
        "the moving frame's origin. Target of issue 11: cubic ≤ max(2.5 × scipy, 3). The "
        "acceleration jump is the largest difference of the one-sided derivatives of the "
        "twist at a knot over the largest derivative along the motion, by one-sided "
        "differences (the best of three steps, accurate to ~1e-9): a C² motion measures that "
        "or less, a C¹ motion jumps by a visible fraction."
    )
    failing = [r["name"] for r in rows if r["cubic"] != "built"]
    qb_built = [r["name"] for r in rows if r["qb"] == "built"]
    kinds: dict[str, int] = {}
    for r in rows:
        if r["qb"] != "built":
            kind = r["qb"].split(" ")[0]
            kinds[kind] = kinds.get(kind, 0) + 1
    add("")
    add(
        f"cubic builds {len(rows) - len(failing)} of {len(rows)} cases"
        + (f" (not: {', '.join(failing)})" if failing else "")
        + f"; qb builds {len(qb_built)} ({', '.join(qb_built) or 'none'}) and refuses "
        + ", ".join(f"{n} with `{k}`" for k, n in sorted(kinds.items()))
        + "."
    )
    if real:
        add("")
        add("### Real trajectories: keyframe prediction")
        add("")
        add(
            "Motion-capture ground truth of the TUM RGB-D benchmark (`tests/data/real`, CC BY "
            "4.0), thinned to every k-th sample; the motion through the keyframes predicts "
            "the samples in between. Target of issue 11: ours (the default) within 20 % (median) "
            "and 50 % (worst) of scipy's errors. The qb column says what `method=\"qb\"` does "
            "with the keyframes."
        )
        add("")
        add("| trajectory | keyframes | qb | position error median, mm: ours / scipy | worst | rotation error median, deg: ours / scipy | worst |")
        add("| --- | --- | --- | --- | --- | --- | --- |")
        for row in real:
            o, s = row["ours"], row["scipy"]
            add(
                f"| {row['file'].removesuffix('.txt')} | every {row['every']} ({row['rate']:.1f} Hz, "
                f"{int(o['keyframes'])}) | {row['qb']} | {o['position_median'] * 1e3:.3f} / {s['position_median'] * 1e3:.3f} | "
                f"{o['position_max'] * 1e3:.2f} / {s['position_max'] * 1e3:.2f} | "
                f"{math.degrees(o['rotation_median']):.3f} / {math.degrees(s['rotation_median']):.3f} | "
                f"{math.degrees(o['rotation_max']):.2f} / {math.degrees(s['rotation_max']):.2f} |"
            )
    return "\n".join(lines)


def write_section(markdown: str, path: Path = BENCHMARKS) -> None:
    """Put ``markdown`` between the corpus markers of BENCHMARKS.md (adding the section
    "Realistic corpus" with its markers at the end of the file if it has none)."""
    text = path.read_text()
    if BEGIN not in text:
        text = text.rstrip("\n") + f"\n\n{SECTION}\n\n{BEGIN}\n{END}\n"
    start = text.index(BEGIN) + len(BEGIN)
    end = text.index(END, start)
    path.write_text(text[:start] + "\n" + markdown.strip() + "\n" + text[end:])


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--write", action="store_true", help="write the tables into BENCHMARKS.md")
    ap.add_argument("--no-real", action="store_true", help="leave out the real trajectories")
    args = ap.parse_args(argv)
    started = time.perf_counter()
    rows = []
    for rec in make_corpus.load_corpus():
        print(f"{rec['name']} ...", file=sys.stderr, flush=True)
        rows.append(measure(rec))
    real = [] if args.no_real else real_rows()
    md = report(rows, real, time.perf_counter() - started)
    print(md)
    if args.write:
        write_section(md)
        print(f"written to {BENCHMARKS}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
