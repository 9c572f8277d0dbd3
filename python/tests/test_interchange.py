"""Saved motions: JSON, dict and pickle round trips, Rust <-> Python through shared files, and
files that are corrupted, truncated or tampered with (docs/motion-format.md).

The JSON form is written and read by the Rust core's ``serde`` code; these tests check that what
Python writes is what Rust writes (byte for byte), that every round trip gives a motion that
evaluates identically (exact equality), and that a bad file is an error, never another motion.
"""

from __future__ import annotations

import copy
import json
import multiprocessing
import pickle
import random
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from conftest import POSES, REPO, projective_distance

import study_kinematics as sk

VECTORS = REPO / "tests" / "vectors"
SAVED = ["motion_c1.json", "motion_sphere_gc1.json", "motion_cubic.json"]
"""Written by ``cargo run -p study-core --features serde --example save_motion``."""


def build_like(d: dict[str, Any]) -> sk.MotionSpline:
    """The motion a saved dict describes, built in Python through the ordinary constructor."""
    if d.get("method", "qb") == "cubic":
        def end(e: Any) -> Any:
            return e if isinstance(e, str) else [*e["twist"]["angular"], *e["twist"]["linear"]]

        c = d["cubic"]
        return sk.MotionSpline(
            d["poses"],
            d["params"],
            method="cubic",
            ends=(end(c["start"]), end(c["end"])),
            closure_tolerance=c["closure_tolerance"],
            max_speed_ratio=d["max_speed_ratio"],
        )
    return sk.MotionSpline(
        d["poses"],
        d["params"],
        method="qb",
        continuity=d["continuity"],
        design_parameters=d.get("design_parameters"),
        end_poses=d.get("end_poses"),
        image=d["image_choice"],
        tolerance=d["tolerance"],
        image_tolerance=d["image_tolerance"],
        max_speed_ratio=d["max_speed_ratio"],
    )


def samples(m: sk.MotionSpline, n: int = 1001) -> np.ndarray:
    t0, t1 = m.parameter_range
    return np.linspace(t0, t1, n)


def assert_same_motion(a: sk.MotionSpline, b: sk.MotionSpline) -> None:
    """Identical evaluation, exactly: poses, Study points, twists, point paths, segments."""
    ts = samples(a)
    assert a.parameter_range == b.parameter_range
    np.testing.assert_array_equal(a.params, b.params)
    np.testing.assert_array_equal(a.poses, b.poses)
    np.testing.assert_array_equal(a.matrices(ts), b.matrices(ts))
    np.testing.assert_array_equal(a.study(ts), b.study(ts))
    np.testing.assert_array_equal(a.twists(ts), b.twists(ts))
    np.testing.assert_array_equal(a.twists(ts, frame="body"), b.twists(ts, frame="body"))
    X = [[0.1, 0.2, 0.3], [-1.0, 0.0, 2.0]]
    np.testing.assert_array_equal(a.points(ts, X), b.points(ts, X))
    assert len(a.segments) == len(b.segments)
    for s, r in zip(a.segments, b.segments):
        np.testing.assert_array_equal(s.bezier_points, r.bezier_points)
        np.testing.assert_array_equal(s.control_points, r.control_points)
    assert (a.image, a.continuity) == (b.image, b.continuity)


@pytest.fixture(scope="module")
def ur5() -> sk.MotionSpline:
    d = json.loads(POSES.read_text(encoding="utf-8"))
    return sk.MotionSpline(d["poses"], d["params"], method="qb")


@pytest.fixture(scope="module")
def with_options() -> sk.MotionSpline:
    """Every option of the schema: user design parameters, end poses, GC1, no quality limit."""
    d = json.loads(POSES.read_text(encoding="utf-8"))
    P, t = np.asarray(d["poses"]), np.asarray(d["params"])
    ends = sk.MotionSpline(P, t, method="qb").matrices([0.3, t[-1] - 0.3])
    design = [[1.0, 1.5], [2.2, 3.0], [3.7, 4.3]]
    return sk.MotionSpline(
        P, t, continuity="GC1", design_parameters=design, end_poses=ends, image="study", max_speed_ratio=None
    , method="qb")


# --- Rust <-> Python through files -------------------------------------------------------


@pytest.mark.parametrize("name", SAVED)
def test_python_writes_the_rust_file_byte_for_byte(name: str) -> None:
    """The motion built in Python from the file's poses and options saves to exactly the text
    Rust wrote (so Rust reads what Python writes: crates/study-core/tests/serde.rs)."""
    text = (VECTORS / name).read_text(encoding="utf-8")
    m = build_like(json.loads(text))
    assert m.to_json(indent=2) + "\n" == text


@pytest.mark.parametrize("name", SAVED)
def test_rust_file_evaluates_like_the_python_build(name: str) -> None:
    text = (VECTORS / name).read_text(encoding="utf-8")
    loaded = sk.MotionSpline.from_json(text)
    assert_same_motion(loaded, build_like(json.loads(text)))


def test_version_1_files_still_load(ur5: sk.MotionSpline) -> None:
    """A file of schema version 1 (before the cubic construction) loads as the paper's
    construction and is written again as version 2."""
    text = (VECTORS / "motion_c1_v1.json").read_text(encoding="utf-8")
    assert '"method"' not in text
    loaded = sk.MotionSpline.from_json(text)
    assert loaded.method == "qb"
    assert_same_motion(loaded, ur5)
    assert json.loads(loaded.to_json())["version"] == 2


def test_rust_file_is_the_shipped_ur5e_motion(ur5: sk.MotionSpline) -> None:
    loaded = sk.MotionSpline.from_json((VECTORS / "motion_c1.json").read_text(encoding="utf-8"))
    assert_same_motion(loaded, ur5)
    sphere = sk.MotionSpline.from_json((VECTORS / "motion_sphere_gc1.json").read_text(encoding="utf-8"))
    assert sphere.image == "sphere" and sphere.continuity == "GC1"


def test_written_file_reads_back(tmp_path: Path, with_options: sk.MotionSpline) -> None:
    path = tmp_path / "motion.json"
    path.write_text(with_options.to_json(), encoding="utf-8")
    assert_same_motion(sk.MotionSpline.from_json(path.read_text(encoding="utf-8")), with_options)


# --- JSON, dict and pickle round trips ---------------------------------------------------


@pytest.mark.parametrize("indent", [None, 0, 1, 4])
def test_json_round_trip(ur5: sk.MotionSpline, with_options: sk.MotionSpline, indent: int | None) -> None:
    for m in (ur5, with_options):
        text = m.to_json(indent=indent)
        assert ("\n" in text) == (indent is not None)
        back = sk.MotionSpline.from_json(text)
        assert_same_motion(back, m)
        assert back.to_json(indent=indent) == text


def test_json_header_and_compact_form(ur5: sk.MotionSpline) -> None:
    text = ur5.to_json()
    assert text.startswith('{"format":"study-motion","version":2,"method":"qb","image":"study","poses":[[[')
    d = json.loads(text)
    # Options that are not given (design parameters, end poses) are absent.
    assert set(d) == {
        "format", "version", "method", "image", "poses", "params", "continuity",
        "image_choice", "tolerance", "image_tolerance", "max_speed_ratio", "segments",
    }
    assert set(d["segments"][0]) == {"knots", "pieces", "control_points", "method"}
    assert set(d["segments"][0]["pieces"][0]) == {"start", "end", "coefficients"}


def test_dict_round_trip(ur5: sk.MotionSpline, with_options: sk.MotionSpline) -> None:
    for m in (ur5, with_options):
        d = m.to_dict()
        assert isinstance(d, dict) and d["format"] == "study-motion"
        assert json.loads(json.dumps(d)) == d  # plain JSON values only
        assert_same_motion(sk.MotionSpline.from_dict(d), m)
        assert d == json.loads(m.to_json())
    d = with_options.to_dict()
    assert d["continuity"] == "GC1" and d["max_speed_ratio"] is None
    assert np.asarray(d["design_parameters"]).shape == (3, 2)
    assert np.asarray(d["end_poses"]).shape == (2, 4, 4)
    # The segments are the motion's exact Bézier form: piece coefficient i is C(4, i) b_i, and
    # sum_i coefficient_i (1 - s)^(4 - i) s^i is the Study point at t = start + s (end - start).
    seg = with_options.segments[1]
    np.testing.assert_array_equal(np.asarray(d["segments"][1]["control_points"]), seg.control_points)
    for piece in d["segments"][1]["pieces"]:
        coefficients = np.asarray(piece["coefficients"])
        for s in (0.0, 0.3, 0.8):
            c = sum(coefficients[i] * (1 - s) ** (4 - i) * s**i for i in range(5))
            t = piece["start"] + s * (piece["end"] - piece["start"])
            assert projective_distance(c, seg.study(t)) < 1e-12


@pytest.mark.parametrize("protocol", range(2, pickle.HIGHEST_PROTOCOL + 1))
def test_pickle_round_trip(ur5: sk.MotionSpline, with_options: sk.MotionSpline, protocol: int) -> None:
    for m in (ur5, with_options):
        back = pickle.loads(pickle.dumps(m, protocol=protocol))
        assert type(back) is sk.MotionSpline
        assert_same_motion(back, m)


def test_pickle_is_the_json_form(ur5: sk.MotionSpline) -> None:
    load, (text,) = ur5.__reduce__()
    assert load == sk.MotionSpline.from_json
    assert text == ur5.to_json()
    assert_same_motion(copy.deepcopy(ur5), ur5)
    assert_same_motion(copy.copy(ur5), ur5)
    # Inside containers, as a process pool ships them.
    back = pickle.loads(pickle.dumps({"motions": [ur5, ur5]}))
    assert_same_motion(back["motions"][1], ur5)


def test_process_pool(ur5: sk.MotionSpline, with_options: sk.MotionSpline) -> None:
    """Motions go to worker processes and come back (spawned workers: nothing is inherited,
    everything is pickled)."""
    ctx = multiprocessing.get_context("spawn")
    ts = samples(ur5, 257)
    with ProcessPoolExecutor(max_workers=2, mp_context=ctx) as pool:
        evaluated = [pool.submit(sk.MotionSpline.matrices, m, ts) for m in (ur5, with_options)]
        twists = pool.submit(sk.MotionSpline.twists, ur5, ts, "body")
        rebuilt = pool.submit(sk.MotionSpline.from_json, with_options.to_json())
        np.testing.assert_array_equal(evaluated[0].result(timeout=120), ur5.matrices(ts))
        np.testing.assert_array_equal(evaluated[1].result(timeout=120), with_options.matrices(ts))
        np.testing.assert_array_equal(twists.result(timeout=120), ur5.twists(ts, frame="body"))
        assert_same_motion(rebuilt.result(timeout=120), with_options)


def test_spherical_and_planar_motions_round_trip() -> None:
    c = np.array([0.3, -0.2, 0.5])
    from scipy.spatial.transform import Rotation

    sph = []
    for i in range(5):
        T = np.eye(4)
        R = Rotation.from_rotvec([0.3 * i, 0.1, 0.2 * i]).as_matrix()
        T[:3, :3], T[:3, 3] = R, c - R @ c
        sph.append(T)
    pla = []
    for i in range(5):
        T = np.eye(4)
        a = 0.5 * i
        T[:2, :2] = [[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]]
        T[:3, 3] = [i, 0.3 * i * i, 0.0]
        pla.append(T)
    for poses, image in ((sph, "sphere"), (pla, "cylinder")):
        m = sk.MotionSpline(poses, method="qb")
        assert m.image == image
        assert_same_motion(sk.MotionSpline.from_json(m.to_json()), m)
        assert_same_motion(pickle.loads(pickle.dumps(m)), m)
        assert m.to_dict()["image"] == image


# --- Bad files are errors, never another motion ------------------------------------------


def test_truncated_files_are_format_errors(ur5: sk.MotionSpline) -> None:
    for text in (ur5.to_json(), ur5.to_json(indent=2)):
        for k in range(1, 40):
            cut = text[: len(text) * k // 40]
            with pytest.raises(sk.FormatError, match="invalid saved motion") as info:
                sk.MotionSpline.from_json(cut)
            assert info.value.kind == "InvalidData"
        with pytest.raises(sk.FormatError):
            sk.MotionSpline.from_json(text[:-1])


@pytest.mark.parametrize(
    "text",
    ["", "null", "[]", "{}", "not json", '{"format": "study-motion"}', "1e400", '{"format": "study-motion", "version": 1'],
)
def test_foreign_text_is_a_format_error(text: str) -> None:
    with pytest.raises(sk.FormatError):
        sk.MotionSpline.from_json(text)


def edit(m: sk.MotionSpline, change: Any) -> str:
    d = m.to_dict()
    change(d)
    return json.dumps(d)


def set_path(d: Any, path: tuple[Any, ...], value: Any) -> None:
    for k in path[:-1]:
        d = d[k]
    d[path[-1]] = value


TAMPERED: list[tuple[str, tuple[Any, ...], Any, type[sk.StudyError], str | None, int | None]] = [
    # what, where, new value, error class, kind, index
    ("coefficient", ("segments", 1, "pieces", 0, "coefficients", 2, 5), "scale", sk.FormatError, "InvalidData", None),
    ("control point", ("segments", 0, "control_points", 1, 3), "scale", sk.FormatError, "InvalidData", None),
    ("knot", ("segments", 2, "knots", 1), "scale", sk.FormatError, "InvalidData", None),
    ("version", ("version",), 3, sk.FormatError, "InvalidData", None),
    ("method", ("method",), "cubic", sk.FormatError, "InvalidData", None),
    ("format tag", ("format",), "something-else", sk.FormatError, "InvalidData", None),
    ("image", ("image",), "sphere", sk.FormatError, "InvalidData", None),
    ("unknown image", ("image",), "torus", sk.FormatError, "InvalidData", None),
    ("continuity", ("continuity",), "GC1", sk.FormatError, "InvalidData", None),
    ("pose not rigid", ("poses", 3, 0, 0), 1.5, sk.PoseError, "NotOrthonormal", 3),
    ("pose last row", ("poses", 5, 3, 1), 0.5, sk.PoseError, "NotAffine", 5),
    ("translation", ("poses", 4, 1, 3), "shift", sk.FormatError, "InvalidData", None),
    ("params order", ("params", 2), 100.0, sk.ParameterError, "ParametersNotIncreasing", None),
    ("image choice", ("image_choice",), "sphere", sk.ImageError, "ImageMismatch", None),
    ("quality limit", ("max_speed_ratio",), 1.0, sk.DegenerateError, "MotionSwings", None),
    ("a number as text", ("tolerance",), "1e-9", sk.FormatError, "InvalidData", None),
]


@pytest.mark.parametrize("case", TAMPERED, ids=[c[0] for c in TAMPERED])
def test_tampered_files_raise_the_matching_error(ur5: sk.MotionSpline, case: tuple[Any, ...]) -> None:
    _, path, value, cls, kind, index = case

    def change(d: Any) -> None:
        if value == "scale":
            old = d
            for k in path:
                old = old[k]
            set_path(d, path, old * (1 + 1e-12) + 1e-300)
        elif value == "shift":
            old = d
            for k in path:
                old = old[k]
            set_path(d, path, old + 1e-9)
        else:
            set_path(d, path, value)

    with pytest.raises(cls) as info:
        sk.MotionSpline.from_json(edit(ur5, change))
    assert isinstance(info.value, sk.StudyError) and isinstance(info.value, ValueError)
    assert info.value.kind == kind
    if index is not None:
        assert info.value.index == index
    if value == "scale" or value == "shift":
        assert "tampered" in str(info.value)


def test_missing_and_extra_segments_are_errors(ur5: sk.MotionSpline) -> None:
    for change in (
        lambda d: d["segments"].pop(),
        lambda d: d["segments"].append(d["segments"][-1]),
        lambda d: d["segments"].reverse(),
        lambda d: d["poses"].pop(),
        lambda d: d["params"].pop(),
        lambda d: d.pop("segments"),
        lambda d: d.pop("poses"),
    ):
        with pytest.raises(sk.StudyError):
            sk.MotionSpline.from_json(edit(ur5, change))


def test_single_character_corruption_never_gives_another_curve(with_options: sk.MotionSpline) -> None:
    """Replace one character of the file by a digit, 300 times: either the file is rejected or it
    describes exactly the same curve (a changed tolerance or quality limit still passes when the
    rebuilt segments are the saved ones bit for bit)."""
    text = with_options.to_json()
    rng = random.Random(7)
    rejected = 0
    for _ in range(300):
        k = rng.randrange(len(text))
        bad = text[:k] + rng.choice("0123456789") + text[k + 1 :]
        if bad == text:
            continue
        try:
            m = sk.MotionSpline.from_json(bad)
        except sk.StudyError:
            rejected += 1
            continue
        for s, r in zip(m.segments, with_options.segments, strict=True):
            np.testing.assert_array_equal(s.bezier_points, r.bezier_points)
    assert rejected > 250


def test_bad_arguments() -> None:
    with pytest.raises(TypeError):
        sk.MotionSpline.from_json(b"{}")  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        sk.MotionSpline.from_dict({"poses": np.eye(4)})  # numpy arrays are not JSON values
    with pytest.raises(sk.FormatError):
        sk.MotionSpline.from_dict([1, 2, 3])  # type: ignore[arg-type]
    with pytest.raises(sk.FormatError):
        sk.MotionSpline.from_dict({"format": "study-motion", "version": float("nan")})
