"""study_kinematics.io: every format read from files written by independent code (numpy,
scipy, csv, json; not our writer), written and read back, the quaternion conventions against
scipy's Rotation on the same numbers, the format guesses, every error path (the message names
the file and the line or pose), the repairs and their warnings, and atomic writing."""

from __future__ import annotations

import csv
import json
import os
import pickle
import stat
import warnings
from pathlib import Path

import numpy as np
import pytest
import study_kinematics as sk
from conftest import POSES
from scipy.spatial.transform import Rotation
from study_kinematics import io as tio

N = 40


def trajectory(n: int = N, seed: int = 0) -> tuple[np.ndarray, np.ndarray, Rotation, np.ndarray]:
    """Times at 30 Hz from a Unix time, random rotations, positions: (times, poses, R, p)."""
    rng = np.random.default_rng(seed)
    t = 1305031102.175304 + np.arange(n) / 30.0
    R = Rotation.random(n, random_state=seed)
    p = rng.normal(size=(n, 3)) * 2.0
    T = np.tile(np.eye(4), (n, 1, 1))
    T[:, :3, :3] = R.as_matrix()
    T[:, :3, 3] = p
    return t, T, R, p


def num(x: float) -> str:
    """A number as text in shortest round-trip form."""
    return repr(float(x))


def write_text(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def tum_text(t: np.ndarray, p: np.ndarray, q_xyzw: np.ndarray) -> str:
    rows = np.column_stack([t, p, q_xyzw])
    return (
        "# timestamp tx ty tz qx qy qz qw\n"
        + "\n".join(" ".join(repr(float(x)) for x in r) for r in rows)
        + "\n"
    )


# --------------------------------------------------------------------------------------------
# Reading files written by independent code; conventions against scipy


def test_tum_from_numpy_is_scalar_last_like_scipy(tmp_path: Path) -> None:
    t, _, R, p = trajectory()
    f = tmp_path / "gt.txt"
    np.savetxt(f, np.column_stack([t, p, R.as_quat()]), fmt="%.17g", header="timestamp tx ty tz qx qy qz qw")
    tr = tio.read(f)
    assert tr.format == "tum" and len(tr) == N
    np.testing.assert_allclose(tr.poses[:, :3, :3], R.as_matrix(), atol=1e-14)
    np.testing.assert_array_equal(tr.poses[:, :3, 3], p)
    np.testing.assert_array_equal(tr.times, t)
    np.testing.assert_array_equal(tr.lines, np.arange(2, N + 2))  # the header is line 1
    assert tr.where(0) == "line 2"


def test_euroc_from_csv_module_is_scalar_first_like_scipy(tmp_path: Path) -> None:
    t, _, R, p = trajectory()
    ns = np.round(t * 1e9).astype(np.int64)
    f = tmp_path / "data.csv"
    with open(f, "w", newline="") as out:
        w = csv.writer(out)
        # the ground-truth files have 17 columns: the extra ones (velocity, biases) are ignored
        w.writerow(
            [
                "#timestamp",
                " p_RS_R_x [m]",
                " p_RS_R_y [m]",
                " p_RS_R_z [m]",
                " q_RS_w []",
                " q_RS_x []",
                " q_RS_y []",
                " q_RS_z []",
                " v_RS_R_x [m s^-1]",
            ]
        )
        for k in range(N):
            w.writerow([int(ns[k]), *map(num, p[k]), *map(num, R[k].as_quat(scalar_first=True)), "0.5"])
    tr = tio.read(f)
    assert tr.format == "euroc"
    np.testing.assert_allclose(tr.poses[:, :3, :3], R.as_matrix(), atol=1e-14)
    np.testing.assert_array_equal(tr.poses[:, :3, 3], p)
    np.testing.assert_allclose(tr.times, ns * 1e-9, rtol=0, atol=0)


def test_kitti_from_numpy_rows_of_the_3x4_matrix(tmp_path: Path) -> None:
    t, T, _, _ = trajectory()
    f = tmp_path / "00.txt"
    np.savetxt(f, T[:, :3, :].reshape(N, 12), fmt="%.17g")
    times = tmp_path / "times.txt"
    np.savetxt(times, t - t[0], fmt="%.6e")  # KITTI's times.txt: seconds from the start
    tr = tio.read(f, times=times)
    assert tr.format == "kitti" and tr.times_path == times
    np.testing.assert_allclose(tr.poses, T, atol=1e-15)
    np.testing.assert_allclose(tr.times, t - t[0], rtol=1e-6)
    assert tio.read(f).times is None  # times only when asked


def test_csv_with_named_columns_in_any_order_and_units(tmp_path: Path) -> None:
    t, _, R, p = trajectory()
    q = R.as_quat()
    f = tmp_path / "poses.csv"
    with open(f, "w", newline="") as out:
        w = csv.writer(out)
        w.writerow(
            [
                "frame",
                "quat_w",
                "position_x",
                "position_y",
                "position_z",
                "quat_x",
                "quat_y",
                "quat_z",
                "timestamp [ns]",
            ]
        )
        for k in range(N):
            w.writerow([f"f{k}", num(q[k, 3]), *map(num, p[k]), *map(num, q[k, :3]), round(t[k] * 1e9)])
    tr = tio.read(f)
    assert tr.format == "csv"
    np.testing.assert_allclose(tr.poses[:, :3, :3], R.as_matrix(), atol=1e-14)
    np.testing.assert_array_equal(tr.poses[:, :3, 3], p)
    np.testing.assert_allclose(tr.times, t, rtol=1e-15)


@pytest.mark.parametrize(
    ("header", "sep"),
    [
        ("t x y z qx qy qz qw", " "),
        ("time\ttx\tty\ttz\tqx\tqy\tqz\tqw", "\t"),
        (
            "%time;field.pose.position.x;field.pose.position.y;field.pose.position.z;"
            "field.pose.orientation.x;field.pose.orientation.y;field.pose.orientation.z;field.pose.orientation.w",
            ";",
        ),
        ("t_ms,p_x,p_y,p_z,q_x,q_y,q_z,q_w", ","),
    ],
)
def test_csv_header_names_and_separators(tmp_path: Path, header: str, sep: str) -> None:
    t, _, R, p = trajectory(5)
    scale = 1e3 if header.startswith("t_ms") else 1.0
    rows = [sep.join(repr(float(x)) for x in [t[k] * scale, *p[k], *R[k].as_quat()]) for k in range(5)]
    f = write_text(tmp_path / "a.csv", "# exported by a test\n" + header + "\n" + "\n".join(rows) + "\n")
    tr = tio.read(f, "csv")
    np.testing.assert_allclose(tr.poses[:, :3, :3], R.as_matrix(), atol=1e-14)
    np.testing.assert_allclose(tr.times, t, rtol=1e-15)


def test_csv_without_time(tmp_path: Path) -> None:
    _, T, R, p = trajectory(4)
    rows = [",".join(repr(float(x)) for x in [*p[k], *R[k].as_quat()]) for k in range(4)]
    tr = tio.read(write_text(tmp_path / "a.csv", "x,y,z,qx,qy,qz,qw\n" + "\n".join(rows)))
    assert tr.times is None
    np.testing.assert_allclose(tr.poses, T, atol=1e-14)


def test_npy_and_json_from_numpy(tmp_path: Path) -> None:
    t, T, _, _ = trajectory()
    np.save(tmp_path / "a.npy", T)
    tr = tio.read(tmp_path / "a.npy")
    assert tr.format == "npy" and tr.times is None and tr.where(3) == "pose 3"
    np.testing.assert_allclose(tr.poses, T, atol=1e-15)
    np.save(tmp_path / "a3x4.npy", T[:, :3, :])
    np.testing.assert_allclose(tio.read(tmp_path / "a3x4.npy").poses, T, atol=1e-15)
    np.save(tmp_path / "t.npy", t)
    np.testing.assert_array_equal(tio.read(tmp_path / "a.npy", times=tmp_path / "t.npy").times, t)
    np.testing.assert_array_equal(tio.read(tmp_path / "a.npy", times=t).times, t)

    (tmp_path / "a.json").write_text(
        json.dumps({"description": "d", "times": t.tolist(), "poses": T.tolist()})
    )
    tr = tio.read(tmp_path / "a.json")
    assert tr.format == "json" and tr.description == "d"
    np.testing.assert_allclose(tr.poses, T, atol=1e-15)
    np.testing.assert_array_equal(tr.times, t)
    (tmp_path / "list.json").write_text(json.dumps(T.tolist()))
    assert tio.read(tmp_path / "list.json").times is None


def test_the_demo_data_file_reads_as_json() -> None:
    if not POSES.exists():
        pytest.skip("not a checkout")
    data = json.loads(POSES.read_text())
    tr = tio.read(POSES)
    assert tr.format == "json" and tr.description == data["description"]
    np.testing.assert_array_equal(tr.times, data["params"])
    np.testing.assert_allclose(tr.poses, data["poses"], atol=1e-15)


def test_saved_motion_reads_as_its_poses_and_the_motion(tmp_path: Path) -> None:
    _, T, _, _ = trajectory(5)
    T[:, :3, :3] = Rotation.from_rotvec(np.outer(np.arange(5), [0.1, 0.2, 0.3])).as_matrix()
    T[:, :3, 3] = np.outer(np.arange(5), [1.0, 0.5, 0.2])
    m = sk.MotionSpline(T, np.arange(5) * 0.5)
    (tmp_path / "m.json").write_text(m.to_json())
    tr = tio.read(tmp_path / "m.json")
    assert tr.format == "motion" and tr.motion is not None
    assert tr.motion.to_json() == m.to_json()
    np.testing.assert_array_equal(tr.times, m.params)
    np.testing.assert_array_equal(tr.poses, m.poses)
    assert tio.write(tmp_path / "again.json", m) == [tmp_path / "again.json"]
    assert (tmp_path / "again.json").read_text() == m.to_json()


# --------------------------------------------------------------------------------------------
# Our writers, read by independent code (conventions), and round trips


def test_tum_writer_read_by_numpy_and_scipy(tmp_path: Path) -> None:
    t, T, R, p = trajectory()
    tio.write(tmp_path / "o.tum", T, t)
    a = np.loadtxt(tmp_path / "o.tum")  # '#' comments skipped
    np.testing.assert_array_equal(a[:, 0], t)  # times in shortest round-trip form: exact
    np.testing.assert_allclose(a[:, 1:4], p, rtol=1e-11)
    assert np.all(a[:, 7] >= 0)  # w >= 0
    np.testing.assert_allclose(Rotation.from_quat(a[:, 4:8]).as_matrix(), R.as_matrix(), atol=1e-11)


def test_euroc_writer_read_by_numpy_and_scipy(tmp_path: Path) -> None:
    t, T, R, p = trajectory()
    tio.write(tmp_path / "o.csv", T, t, "euroc")
    lines = (tmp_path / "o.csv").read_text().splitlines()
    assert lines[0].startswith("#timestamp [ns],p_RS_R_x [m]")
    a = np.loadtxt(tmp_path / "o.csv", delimiter=",", dtype=np.float64)
    ns = np.array([int(x.split(",")[0]) for x in lines[1:]])
    np.testing.assert_array_equal(ns, np.round(t * 1e9).astype(np.int64))
    np.testing.assert_allclose(a[:, 1:4], p, rtol=1e-11)
    np.testing.assert_allclose(
        Rotation.from_quat(a[:, 4:8], scalar_first=True).as_matrix(), R.as_matrix(), atol=1e-11
    )


def test_kitti_writer_and_its_times_file(tmp_path: Path) -> None:
    t, T, _, _ = trajectory()
    files = tio.write(tmp_path / "o.txt", T, t, "kitti")
    assert (
        files
        == [tmp_path / "o.txt", tmp_path / "o.times.txt"]
        == [tmp_path / "o.txt", tio.times_path_for(tmp_path / "o.txt")]
    )
    np.testing.assert_allclose(np.loadtxt(files[0]).reshape(N, 3, 4), T[:, :3, :], rtol=1e-11, atol=1e-12)
    np.testing.assert_array_equal(np.loadtxt(files[1]), t)
    assert tio.write(tmp_path / "p.txt", T, None, "kitti") == [tmp_path / "p.txt"]
    assert not (tmp_path / "p.times.txt").exists()
    files = tio.write(tmp_path / "q.txt", T, t, "kitti", times_path=tmp_path / "stamps.txt")
    assert files[1] == tmp_path / "stamps.txt"


def test_csv_json_npy_writers_read_by_independent_code(tmp_path: Path) -> None:
    t, T, R, _ = trajectory()
    tio.write(tmp_path / "o.csv", T, t)
    with open(tmp_path / "o.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == ["t", "x", "y", "z", "qx", "qy", "qz", "qw"]
    q = np.array([[float(r[k]) for k in ("qx", "qy", "qz", "qw")] for r in rows])
    np.testing.assert_allclose(Rotation.from_quat(q).as_matrix(), R.as_matrix(), atol=1e-11)
    tio.write(tmp_path / "o.json", T, t, description="mine")
    d = json.loads((tmp_path / "o.json").read_text())
    assert d["description"] == "mine" and d["times"] == t.tolist() and d["poses"] == T.tolist()
    files = tio.write(tmp_path / "o.npy", T, t)
    np.testing.assert_array_equal(np.load(files[0]), T)
    np.testing.assert_array_equal(np.loadtxt(files[1]), t)


@pytest.mark.parametrize(
    ("fmt", "name"),
    [
        ("tum", "a.tum"),
        ("kitti", "a.txt"),
        ("euroc", "a.csv"),
        ("csv", "a.csv"),
        ("npy", "a.npy"),
        ("json", "a.json"),
    ],
)
@pytest.mark.parametrize("digits", [12, 17])
def test_round_trip_every_format(tmp_path: Path, fmt: str, name: str, digits: int) -> None:
    t, T, _, _ = trajectory()
    files = tio.write(tmp_path / name, T, t, fmt, digits=digits)
    back = tio.read(files[0], fmt, times=files[1] if len(files) > 1 else None)
    assert back.format == fmt
    atol = 1e-15 if fmt in ("npy", "json") or digits == 17 else 1e-11
    np.testing.assert_allclose(back.poses, T, rtol=0, atol=atol)
    assert back.times is not None
    if fmt == "euroc":  # integer nanoseconds; float64 seconds resolve 0.24 us at this epoch
        np.testing.assert_allclose(back.times, t, rtol=0, atol=3e-7)
    else:
        np.testing.assert_array_equal(back.times, t)
    # read -> write -> read again gives the same numbers: the text is stable
    again = tio.write(tmp_path / ("2" + name), back.poses, back.times, fmt, digits=digits)
    back2 = tio.read(again[0], fmt, times=again[1] if len(again) > 1 else None)
    np.testing.assert_allclose(back2.poses, back.poses, rtol=0, atol=1e-15 if digits == 17 else 1e-11)


def test_quaternion_conversion_on_hard_rotations(tmp_path: Path) -> None:
    """Half-turns about every axis, tiny angles and random ones: the TUM writer's quaternions
    give scipy's matrices, and read back."""
    rotvecs = np.concatenate(
        [
            np.pi * np.eye(3),
            -np.pi * np.eye(3),
            np.pi * np.array([[1.0, 1.0, 0.0], [0.0, 1.0, -1.0]]) / np.sqrt(2),
            1e-9 * np.eye(3),
            np.zeros((1, 3)),
            Rotation.random(50, random_state=5).as_rotvec(),
        ]
    )
    R = Rotation.from_rotvec(rotvecs)
    T = np.tile(np.eye(4), (len(R), 1, 1))
    T[:, :3, :3] = R.as_matrix()
    tio.write(tmp_path / "h.tum", T, np.arange(len(R), dtype=float), digits=17)
    a = np.loadtxt(tmp_path / "h.tum")
    np.testing.assert_allclose(Rotation.from_quat(a[:, 4:8]).as_matrix(), R.as_matrix(), atol=2e-15)
    np.testing.assert_allclose(tio.read(tmp_path / "h.tum").poses, T, atol=2e-15)


# --------------------------------------------------------------------------------------------
# Guessing the format


@pytest.mark.parametrize(
    ("name", "content", "expected"),
    [
        ("a.txt", "# c\n1 0 0 0 0 0 0 1\n", "tum"),
        ("a.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n", "kitti"),
        ("a", "1 0 0 0 0 0 0 1\n", "tum"),
        ("a.csv", "#timestamp [ns],p_RS_R_x [m]\n1,0,0,0,1,0,0,0\n", "euroc"),
        ("a.csv", "t,x,y,z,qx,qy,qz,qw\n1,0,0,0,0,0,0,1\n", "csv"),
        ("a.dat", '{"poses": []}', "json"),
        ("a.tum", "", "tum"),
        ("a.json", '{"format": "study-motion"}', "motion"),
    ],
)
def test_guess_format(tmp_path: Path, name: str, content: str, expected: str) -> None:
    assert tio.guess_format(write_text(tmp_path / name, content)) == expected


@pytest.mark.parametrize(
    ("name", "content"), [("a.txt", "1 2 3 4 5 6 7\n"), ("a.csv", "1,2,3,4,5,6,7,8\n"), ("a.txt", "")]
)
def test_undecided_format_asks_for_format(tmp_path: Path, name: str, content: str) -> None:
    f = write_text(tmp_path / name, content)
    with pytest.raises(tio.UnknownFormatError, match=r"give format= \(one of tum, kitti"):
        tio.read(f)


def test_guess_format_for_writing(tmp_path: Path) -> None:
    g = tio.guess_format
    assert g(tmp_path / "o.csv", for_writing=True) == "csv"
    assert g(tmp_path / "o.csv", for_writing=True, preferred="euroc") == "euroc"
    assert g(tmp_path / "o.tum", for_writing=True, preferred="kitti") == "tum"
    assert g(tmp_path / "o.txt", for_writing=True, preferred="kitti") == "kitti"
    assert g(tmp_path / "o.json", for_writing=True) == "json"
    assert g(tmp_path / "o.traj", for_writing=True, preferred="tum") == "tum"
    with pytest.raises(tio.UnknownFormatError, match=r"'\.txt'; give format="):
        g(tmp_path / "o.txt", for_writing=True)
    _, T, _, _ = trajectory(3)
    with pytest.raises(tio.UnknownFormatError, match=r"o\.txt"):
        tio.write(tmp_path / "o.txt", T, np.arange(3.0))


# --------------------------------------------------------------------------------------------
# Bad files: the error names the file and the line (or pose)


def tum_lines(n: int = 5) -> list[str]:
    t, _, R, p = trajectory(n)
    return tum_text(t, p, R.as_quat()).splitlines()


def bad(tmp_path: Path, text: str, name: str = "bad.txt", **kw: object) -> tio.TrajectoryError:
    f = write_text(tmp_path / name, text)
    with pytest.raises(tio.TrajectoryError) as info:
        tio.read(f, **kw)  # type: ignore[arg-type]
    e = info.value
    assert isinstance(e, sk.FormatError) and isinstance(e, ValueError)
    assert str(e).startswith(str(f)), str(e)
    return e


def test_tum_errors_name_file_and_line(tmp_path: Path) -> None:
    lines = tum_lines()
    e = bad(tmp_path, "\n".join(lines[:3] + [" ".join(lines[3].split()[:7])] + lines[4:]))
    assert e.line == 4 and ", line 4: 7 values, a TUM line has 8 (timestamp tx ty tz qx qy qz qw)" in str(e)
    fields = lines[2].split()
    fields[2] = "abc"
    e = bad(tmp_path, "\n".join(lines[:2] + [" ".join(fields)] + lines[3:]), format="tum")
    assert e.line == 3 and "'abc' is not a number (ty)" in str(e)
    e = bad(tmp_path, "\n".join(lines[:5] + [lines[5].rsplit(" ", 1)[0] + " nan"]), format="tum")
    assert e.line == 6 and "'nan' is not a finite number (qw)" in str(e)
    e = bad(
        tmp_path,
        "\n".join(lines[:2] + [" ".join(lines[2].split()[:4] + ["0", "0", "0", "0"])] + lines[3:]),
        format="tum",
    )
    assert e.line == 3 and "the quaternion is zero" in str(e) and e.index == 1


def test_time_stamps_decreasing_and_repeated(tmp_path: Path) -> None:
    lines = tum_lines(6)
    swapped = lines[:3] + [lines[4], lines[3]] + lines[5:]
    e = bad(tmp_path, "\n".join(swapped))
    assert e.line == 5 and "time stamps must increase" in str(e) and "(line 4)" in str(e)
    # line 5 with the time stamp of line 4
    repeat = lines[:4] + [lines[3].split(" ", 1)[0] + " " + lines[4].split(" ", 1)[1]] + lines[5:]
    e = bad(tmp_path, "\n".join(repeat), duplicates="error")
    assert e.line == 5 and "repeats that of line 4" in str(e)
    f = write_text(tmp_path / "dup.txt", "\n".join(repeat))
    with pytest.warns(
        tio.DuplicateTimeWarning, match=r"dup.txt: 1 pose\(s\) with a repeated time stamp dropped \(line 5;"
    ):
        tr = tio.read(f)
    assert len(tr) == 5 and 5 not in tr.lines.tolist()
    with pytest.raises(ValueError, match="duplicates must be"):
        tio.read(f, duplicates="keep")  # type: ignore[arg-type]


def test_non_unit_quaternion_is_normalised_with_a_warning(tmp_path: Path) -> None:
    t, _, R, p = trajectory(5)
    q = R.as_quat()
    q[2] *= 1.0 + 5e-5  # within the tolerance: silently
    f = write_text(tmp_path / "a.txt", tum_text(t, p, q))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        tr = tio.read(f)
    np.testing.assert_allclose(tr.poses[:, :3, :3], R.as_matrix(), atol=1e-14)
    q[3] *= 1.5
    f = write_text(tmp_path / "b.txt", tum_text(t, p, q))
    with pytest.warns(
        tio.QuaternionNormalizedWarning,
        match=r"b.txt: 1 quaternion\(s\) .* normalised \(line 5; largest \|norm - 1\| = 0.5",
    ):
        tr = tio.read(f)
    np.testing.assert_allclose(
        tr.poses[:, :3, :3], Rotation.from_quat(q).as_matrix(), atol=1e-14
    )  # scipy normalises too
    assert issubclass(tio.QuaternionNormalizedWarning, tio.TrajectoryWarning)
    assert issubclass(tio.TrajectoryWarning, UserWarning)


def test_kitti_rotation_repaired_or_rejected(tmp_path: Path) -> None:
    _, T, _, _ = trajectory(4)
    rows = T[:, :3, :].reshape(4, 12).copy()
    noisy = rows.copy()
    noisy[2, [0, 5]] += 1e-2  # line 3: far from orthonormal
    f = tmp_path / "k.txt"
    np.savetxt(f, noisy, fmt="%.17g")
    with pytest.warns(
        tio.RotationOrthonormalizedWarning, match=r"k.txt: 1 rotation block\(s\) .* \(line 3; largest"
    ):
        tr = tio.read(f)
    M = noisy[2].reshape(3, 4)[:, :3]
    u, _, vt = np.linalg.svd(M)
    np.testing.assert_allclose(tr.poses[2, :3, :3], u @ vt, atol=1e-15)  # the nearest rotation
    np.testing.assert_allclose(tr.poses[2, :3, :3].T @ tr.poses[2, :3, :3], np.eye(3), atol=1e-15)
    np.testing.assert_allclose(tr.poses[[0, 1, 3]], T[[0, 1, 3]], atol=1e-15)

    mirrored = rows.copy()
    mirrored[1, [0, 1, 2]] *= -1  # a reflection on line 2
    np.savetxt(f, mirrored, fmt="%.17g")
    with pytest.raises(tio.TrajectoryError, match=r"k.txt, line 2: the rotation block is a reflection"):
        tio.read(f)
    singular = rows.copy()
    singular[3, [0, 1, 2]] = 0.0
    np.savetxt(f, singular, fmt="%.17g")
    with pytest.raises(tio.TrajectoryError, match=r"k.txt, line 4: the rotation block is singular"):
        tio.read(f)
    e = bad(
        tmp_path,
        "\n".join(" ".join(["1"] * (12 if k != 2 else 11)) for k in range(4)),
        name="k2.txt",
        format="kitti",
    )
    assert e.line == 3 and "11 values, a KITTI line has 12" in str(e)


def test_euroc_errors(tmp_path: Path) -> None:
    head = "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []\n"
    e = bad(tmp_path, head + "1,0,0,0,1,0,0,0\n2.5,0,0,0,1,0,0,0\n", name="e.csv")
    assert e.line == 3 and "'2.5' is not a time stamp in integer nanoseconds" in str(e)
    e = bad(tmp_path, head + "1,0,0,0,1,0,0,0\n2,0,0,0,1,0,0\n", name="e.csv")
    assert e.line == 3 and "7 values, an EuRoC line has at least 8" in str(e)
    e = bad(tmp_path, head + "1,0,0,0,1,0,0,0\n2,0,x,0,1,0,0,0\n", name="e.csv")
    assert e.line == 3 and "'x' is not a number (p_y)" in str(e)


def test_csv_errors(tmp_path: Path) -> None:
    e = bad(tmp_path, "t,x,y,z,qx,qy,qz\n1,0,0,0,0,0,0\n", name="c.csv")
    assert e.line == 1 and "the header names no column for qw (found: 't', 'x'" in str(e)
    e = bad(tmp_path, "t,x,tx,y,z,qx,qy,qz,qw\n", name="c.csv")
    assert e.line == 1 and "the columns 'x' and 'tx' both name x" in str(e)
    e = bad(tmp_path, "time [min],x,y,z,qx,qy,qz,qw\n", name="c.csv")
    assert e.line == 1 and "unit 'min'" in str(e)
    e = bad(tmp_path, "t,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,1\n\n1,0,0,0,0,0,1\n", name="c.csv")
    assert e.line == 4 and "7 values under a header of 8 columns" in str(e)
    e = bad(tmp_path, "0,0,0,0,0,0,0,1\n", name="c.csv", format="csv")
    assert e.line == 1 and "no header line" in str(e)
    e = bad(tmp_path, "t,x,y,z,qx,qy,qz,qw,note\n0,0,0,0,0,0,0,1,a\n1,0,0,0,0,0,0,one,b\n", name="c.csv")
    assert e.line == 3 and "'one' is not a number (qw)" in str(e)


def test_npy_json_and_motion_errors(tmp_path: Path) -> None:
    _, T, _, _ = trajectory(4)
    np.save(tmp_path / "a.npy", T[:, :3, :3])
    with pytest.raises(
        tio.TrajectoryError,
        match=r"a.npy: expected real poses of shape \(N, 4, 4\) or \(N, 3, 4\), got float64 of shape \(4, 3, 3\)",
    ):
        tio.read(tmp_path / "a.npy")
    U = T.copy()
    U[2, 3] = [0.0, 0.0, 1.0, 1.0]
    np.save(tmp_path / "a.npy", U)
    with pytest.raises(
        tio.TrajectoryError,
        match=r"a.npy, pose 2: the last row is \[0.0, 0.0, 1.0, 1.0\], not \[0, 0, 0, 1\]",
    ) as info:
        tio.read(tmp_path / "a.npy")
    assert info.value.index == 2 and info.value.line is None
    U = T.copy()
    U[1, 0, 3] = np.inf
    np.save(tmp_path / "a.npy", U)
    with pytest.raises(
        tio.TrajectoryError, match=r"a.npy, pose 1: the matrix has a value that is not a finite number"
    ):
        tio.read(tmp_path / "a.npy")
    e = bad(tmp_path, '{"poses": [\n  [1, 2\n', name="a.json")
    assert e.line == 3 and "not JSON" in str(e)
    e = bad(tmp_path, '{"pose": []}', name="a.json")
    assert "a JSON object with the key 'poses' expected, found the keys ['pose']" in str(e)
    e = bad(tmp_path, json.dumps({"times": [0, 1], "poses": T.tolist()}), name="a.json")
    assert "2 times for 4 poses" in str(e)
    e = bad(
        tmp_path, json.dumps({"times": [0, 1, 1, 2], "poses": T.tolist()}), name="a.json", duplicates="error"
    )
    assert e.index == 2 and "a.json, pose 2: the time stamp 1.0 repeats that of pose 1" in str(e)
    e = bad(
        tmp_path,
        json.dumps({"times": [0, 1, 2, 3], "params": [0, 1, 2, 3], "poses": T.tolist()}),
        name="a.json",
    )
    assert "both 'times' and 'params' given" in str(e)
    e = bad(tmp_path, json.dumps({"poses": [[[1, 0], [0, 1]]]}), name="a.json")
    assert "'poses' must be N matrices 4x4 (or 3x4), got an array of shape (1, 2, 2)" in str(e)
    e = bad(tmp_path, json.dumps({"poses": [["a"] * 4] * 4}), name="a.json")
    assert "'poses' is not a list of 4x4 matrices of numbers" in str(e)
    e = bad(tmp_path, json.dumps({"times": ["x", 1, 2, 3], "poses": T.tolist()}), name="a.json")
    assert "the times are not a list of numbers" in str(e)
    np.save(tmp_path / "good.npy", T)
    np.save(tmp_path / "t.npy", np.zeros((4, 1)))
    with pytest.raises(
        tio.TrajectoryError, match=r"t\.npy: a times \.npy must hold real numbers of shape \(N,\)"
    ):
        tio.read(tmp_path / "good.npy", times=tmp_path / "t.npy")
    m = sk.MotionSpline(sk.io.read(POSES).poses) if POSES.exists() else None
    if m is not None:
        d = json.loads(m.to_json())
        d["segments"][0]["knots"][1] += 1e-3
        e = bad(tmp_path, json.dumps(d), name="m.json")
        assert "not a saved motion that loads" in str(e) and isinstance(e.__cause__, sk.StudyError)


def test_times_file_errors(tmp_path: Path) -> None:
    _, T, _, _ = trajectory(4)
    np.save(tmp_path / "a.npy", T)
    times = write_text(tmp_path / "t.txt", "0\n1\n2\n")
    with pytest.raises(tio.TrajectoryError, match=r"t.txt: 3 times for the 4 poses of .*a.npy"):
        tio.read(tmp_path / "a.npy", times=times)
    write_text(times, "# times\n0\n1\n0.5\n3\n")
    with pytest.raises(
        tio.TrajectoryError, match=r"t.txt, line 4: time stamps must increase: 0.5 follows 1.0 \(line 3\)"
    ):
        tio.read(tmp_path / "a.npy", times=times)
    write_text(times, "0\n1\n2 3\n3\n")
    with pytest.raises(tio.TrajectoryError, match=r"t.txt, line 3: 2 values"):
        tio.read(tmp_path / "a.npy", times=times)
    with pytest.raises(tio.TrajectoryError, match=r"times of shape \(2,\) given for 4 poses"):
        tio.read(tmp_path / "a.npy", times=[0.0, 1.0])
    with pytest.raises(ValueError, match="times= is for the formats without time stamps"):
        tio.read(write_text(tmp_path / "a.tum", "\n".join(tum_lines())), times=[0.0])


def test_not_text_and_missing_files(tmp_path: Path) -> None:
    (tmp_path / "b.txt").write_bytes(b"1 2 \xff\xfe")
    with pytest.raises(tio.TrajectoryError, match=r"b\.txt: not a text file"):
        tio.read(tmp_path / "b.txt", "tum")
    with pytest.raises(FileNotFoundError):
        tio.read(tmp_path / "missing.txt")
    with pytest.raises(ValueError, match="format must be one of"):
        tio.read(tmp_path / "b.txt", "ply")


def test_error_attributes_and_pickling() -> None:
    e = tio.TrajectoryError("x.txt", "it is wrong", line=3, index=1)
    assert (e.path, e.line, e.index, e.reason, str(e)) == (
        "x.txt",
        3,
        1,
        "it is wrong",
        "x.txt, line 3: it is wrong",
    )
    f = pickle.loads(pickle.dumps(e))
    assert type(f) is tio.TrajectoryError and str(f) == str(e) and f.line == 3
    assert str(tio.TrajectoryError(None, "no pose", index=4)) == "<data>, pose 4: no pose"


def test_writer_rejects_bad_data(tmp_path: Path) -> None:
    t, T, _, _ = trajectory(3)
    with pytest.raises(ValueError, match="the tum format needs time stamps"):
        tio.write(tmp_path / "o.tum", T)
    with pytest.raises(ValueError, match=r"expected poses of shape \(N, 4, 4\)"):
        tio.write(tmp_path / "o.tum", T[:, :3], t)
    with pytest.raises(ValueError, match=r"expected times of shape \(3,\)"):
        tio.write(tmp_path / "o.tum", T, t[:2])
    U = T.copy()
    U[1, :3, :3] *= 2
    with pytest.raises(tio.TrajectoryError, match="pose 1: the rotation block is not a rotation"):
        tio.write(tmp_path / "o.tum", U, t)
    with pytest.raises(ValueError, match="digits must be"):
        tio.write(tmp_path / "o.tum", T, t, digits=20)
    with pytest.raises(ValueError, match="the format 'motion' saves a MotionSpline"):
        tio.write(tmp_path / "o.json", T, t, "motion")
    assert not list(tmp_path.iterdir())


# --------------------------------------------------------------------------------------------
# Atomic writing


def test_failed_write_leaves_the_old_file_and_no_temporary(tmp_path: Path) -> None:
    t, T, _, _ = trajectory(50_000, seed=1)
    out = tmp_path / "o.tum"
    out.write_text("the old content\n")
    calls = []

    def fail_midway(done: int, total: int) -> None:
        calls.append(done)
        if len(calls) == 2:  # after the first block of lines was written
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        tio.write(out, T, t, progress=fail_midway)
    assert out.read_text() == "the old content\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o.tum"]

    new = tmp_path / "new.txt"
    with pytest.raises(KeyboardInterrupt):
        calls.clear()
        tio.write(new, T, t, "kitti", progress=fail_midway)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o.tum"]  # neither new.txt nor new.times.txt


def test_failed_rename_leaves_no_temporary(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    t, T, _, _ = trajectory(5)

    def broken(src: str, dst: str) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(tio.os, "replace", broken)
    with pytest.raises(OSError, match="No space left"):
        tio.write(tmp_path / "o.tum", T, t)
    assert not list(tmp_path.iterdir())


def test_written_files_get_the_usual_permissions(tmp_path: Path) -> None:
    t, T, _, _ = trajectory(3)
    umask = os.umask(0o022)
    try:
        tio.write(tmp_path / "o.tum", T, t)
    finally:
        os.umask(umask)
    assert stat.S_IMODE((tmp_path / "o.tum").stat().st_mode) == 0o644  # not mkstemp's 0o600
    os.chmod(tmp_path / "o.tum", 0o640)
    tio.write(tmp_path / "o.tum", T, t)
    assert stat.S_IMODE((tmp_path / "o.tum").stat().st_mode) == 0o640  # a replaced file keeps its mode


def test_progress_is_reported_for_long_writes_and_reads(tmp_path: Path) -> None:
    t, T, _, _ = trajectory(45_000, seed=2)
    seen: list[tuple[int, int]] = []
    tio.write(tmp_path / "o.tum", T, t, progress=lambda d, n: seen.append((d, n)))
    assert seen == [(20_000, 45_000), (40_000, 45_000), (45_000, 45_000)]
    seen.clear()
    tio.read(tmp_path / "o.tum", progress=lambda d, n: seen.append((d, n)))
    assert seen and seen[-1][0] == seen[-1][1] >= 45_000  # ends at done == total


def test_real_tum_ground_truth() -> None:
    """The TUM RGB-D ground truth shipped in tests/data/real (quaternions rounded to 4 decimals:
    normalised silently; one repeated time stamp in fr2_desk... if any, dropped)."""
    real = POSES.parent / "real"
    if not real.exists():
        pytest.skip("no real data in this checkout")
    for f in sorted(real.glob("*.txt")):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            tr = tio.read(f)
        assert tr.format == "tum" and len(tr) > 2900
        assert all(issubclass(w.category, tio.DuplicateTimeWarning) for w in caught), [
            str(w.message) for w in caught
        ]
        assert np.all(np.diff(tr.times) > 0)
        R = tr.poses[:, :3, :3]
        np.testing.assert_allclose(
            np.einsum("nki,nkj->nij", R, R), np.broadcast_to(np.eye(3), R.shape), atol=1e-14
        )
