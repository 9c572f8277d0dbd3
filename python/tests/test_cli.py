"""The command line (study_kinematics.cli): end to end in a subprocess through the installed
``study-kinematics`` entry point and ``python -m study_kinematics``, and in process for the
exit statuses (0 ok, 1 bad data, 2 wrong command line), the one-line errors naming the file and
the line, the reports, the refusal to overwrite the input, and the progress bar."""

from __future__ import annotations

import io as stdio
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import study_kinematics as sk
from conftest import POSES
from scipy.spatial.transform import Rotation
from study_kinematics import cli
from study_kinematics import io as tio

PNG = b"\x89PNG\r\n\x1a\n"
T0 = 1305031102.175304
"""A Unix time stamp like those of the TUM RGB-D ground truth."""


def screw_motion(n: int = 61, rate: float = 30.0) -> tuple[np.ndarray, np.ndarray]:
    """Times from T0 at ``rate`` and poses of a smooth motion: a screw about a tilted axis
    while the origin also circles (the kind of data the QB construction handles)."""
    t = np.arange(n) / rate
    P = np.tile(np.eye(4), (n, 1, 1))
    P[:, :3, :3] = Rotation.from_rotvec(np.outer(t, [0.2, 0.3, 1.0])).as_matrix()
    P[:, :3, 3] = np.outer(t, [0.5, 0.1, 0.2]) + np.column_stack([np.cos(t), np.sin(t), 0 * t])
    return T0 + t, P


def write_tum(path: Path, t: np.ndarray, P: np.ndarray) -> Path:
    """A TUM file written by numpy and scipy (not by our writer)."""
    q = Rotation.from_matrix(P[:, :3, :3]).as_quat()
    np.savetxt(
        path, np.column_stack([t, P[:, :3, 3], q]), fmt="%.17g", header="timestamp tx ty tz qx qy qz qw"
    )
    return path


def run(*args: str, module: bool = False, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    """The installed command (or ``python -m study_kinematics``) in a subprocess."""
    if module:
        cmd = [sys.executable, "-m", "study_kinematics", *args]
    else:
        exe = Path(sys.executable).with_name("study-kinematics")
        assert exe.exists(), f"the entry point is not installed next to {sys.executable}"
        cmd = [str(exe), *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=300, cwd=cwd)


def call(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    status = cli.main(list(args))
    out, err = capsys.readouterr()
    return status, out, err


def one_line_error(err: str) -> str:
    lines = [line for line in err.splitlines() if "warning:" not in line]
    assert len(lines) == 1, err
    return lines[0]


# --------------------------------------------------------------------------------------------
# End to end, in a subprocess


def test_tum_30_hz_resampled_to_200_hz_by_the_entry_point(tmp_path: Path) -> None:
    t, P = screw_motion()
    src = write_tum(tmp_path / "walk.txt", t, P)
    r = run("interpolate", str(src), "-o", str(tmp_path / "walk_200hz.txt"), "--rate", "200")
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""
    a = np.loadtxt(tmp_path / "walk_200hz.txt")
    assert len(a) == 401  # 2 s at 200 Hz, both ends
    np.testing.assert_allclose(np.diff(a[:, 0]), 0.005, atol=1e-6)
    assert a[0, 0] == t[0]
    # every 20th output time is every 3rd input time: the motion interpolates the poses (to
    # 1e-6: at a Unix time, float64 seconds resolve 2.4e-7 s, and the speeds are about 1)
    R_out = Rotation.from_quat(a[::20, 4:8]).as_matrix()
    np.testing.assert_allclose(R_out, P[::3, :3, :3], atol=1e-6)
    np.testing.assert_allclose(a[::20, 1:4], P[::3, :3, 3], atol=1e-6)
    report = r.stdout
    assert f"read {src} (tum): 61 poses, 2 s, 30 Hz" in report
    assert "401 poses at 200 Hz" in report
    assert "interpolation error at the input poses:" in report
    assert "peak angular speed" in report and "peak speed of the origin" in report
    assert "quality: speed ratio" in report


def test_python_m_study_kinematics_runs_the_same_command(tmp_path: Path) -> None:
    t, P = screw_motion(31)
    src = write_tum(tmp_path / "a.tum", t, P)
    r = run("interpolate", str(src), "-o", str(tmp_path / "b.csv"), "--count", "50", module=True)
    assert r.returncode == 0, r.stderr
    back = tio.read(tmp_path / "b.csv")
    assert back.format == "csv" and len(back) == 50
    np.testing.assert_allclose(back.poses[[0, -1]], P[[0, -1]], atol=1e-6)
    r = run("--version", module=True)
    assert r.returncode == 0 and r.stdout.strip() == f"python -m study_kinematics {sk.__version__}"


def test_kitti_with_its_times_file(tmp_path: Path) -> None:
    _, P = screw_motion(41, 10.0)
    np.savetxt(tmp_path / "00.txt", P[:, :3, :].reshape(-1, 12), fmt="%.12e")
    np.savetxt(tmp_path / "times.txt", np.arange(41) / 10.0, fmt="%.6e")  # KITTI's: seconds from the start
    out = tmp_path / "00_dense.txt"
    r = run(
        "interpolate",
        str(tmp_path / "00.txt"),
        "--input-times",
        str(tmp_path / "times.txt"),
        "-o",
        str(out),
        "--rate",
        "50",
    )
    assert r.returncode == 0, r.stderr
    assert f"wrote {out} and {tmp_path / '00_dense.times.txt'} (kitti): 201 poses at 50 Hz" in r.stdout
    dense = np.loadtxt(out).reshape(-1, 3, 4)
    times = np.loadtxt(tmp_path / "00_dense.times.txt")
    assert len(dense) == len(times) == 201
    np.testing.assert_allclose(dense[::5], P[:, :3, :], atol=1e-9)
    # without the times, --rate cannot work: a usage error that says what to do
    r = run("interpolate", str(tmp_path / "00.txt"), "-o", str(tmp_path / "x.txt"), "--rate", "50")
    assert r.returncode == 2 and "--rate needs time stamps" in r.stderr and "--input-times" in r.stderr
    assert not (tmp_path / "x.txt").exists()


def test_euroc_csv_and_npy_inputs(tmp_path: Path) -> None:
    t, P = screw_motion(31)
    q = Rotation.from_matrix(P[:, :3, :3]).as_quat(scalar_first=True)
    rows = [
        f"{round(ti * 1e9)}," + ",".join(repr(float(x)) for x in [*p, *qq])
        for ti, p, qq in zip(t, P[:, :3, 3], q)
    ]
    head = "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []"
    (tmp_path / "data.csv").write_text(head + "\n" + "\n".join(rows) + "\n")
    r = run("interpolate", str(tmp_path / "data.csv"), "-o", str(tmp_path / "out.csv"), "--rate", "100")
    assert r.returncode == 0, r.stderr
    out = tio.read(tmp_path / "out.csv")
    assert out.format == "euroc" and len(out) == 101  # the input's format, as -o's extension allows it
    np.testing.assert_allclose(out.poses[::10], P[::3], atol=1e-6)  # times at a Unix time: 2.4e-7 s

    np.save(tmp_path / "poses.npy", P)
    r = run("interpolate", str(tmp_path / "poses.npy"), "-o", str(tmp_path / "dense.npy"), "--count", "91")
    assert r.returncode == 0, r.stderr
    dense = np.load(tmp_path / "dense.npy")
    assert dense.shape == (91, 4, 4) and not (tmp_path / "dense.times.txt").exists()  # no times in, none out
    np.testing.assert_allclose(dense[::3], P, atol=1e-9)  # uniform parameters t_i = i


def test_bad_files_exit_1_naming_file_and_line_and_write_nothing(tmp_path: Path) -> None:
    t, P = screw_motion(10)
    good = write_tum(tmp_path / "good.txt", t, P).read_text().splitlines()
    cases = {
        "columns.txt": (
            good[:4] + [" ".join(good[4].split()[:7])] + good[5:],
            "line 5: 7 values, a TUM line has 8",
        ),
        "number.txt": (good[:3] + [good[3].replace(" ", " x", 1)] + good[4:], "line 4: 'x"),
        "order.txt": (good[:6] + [good[7], good[6]] + good[8:], "line 8: time stamps must increase"),
        "zero.txt": (
            good[:2] + [" ".join(good[2].split()[:4] + ["0"] * 4)] + good[3:],
            "line 3: the quaternion is zero",
        ),
    }
    for name, (lines, expected) in cases.items():
        (tmp_path / name).write_text("\n".join(lines) + "\n")
        out = tmp_path / f"out_{name}"
        r = run("interpolate", str(tmp_path / name), "-o", str(out), "--rate", "100")
        assert r.returncode == 1, (name, r.stderr)
        line = one_line_error(r.stderr)
        assert str(tmp_path / name) in line and expected in line, line
        assert "Traceback" not in r.stderr
        assert not out.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "columns.txt",
        "good.txt",
        "number.txt",
        "order.txt",
        "zero.txt",
    ]


def test_real_motion_capture_ground_truth_resampled(tmp_path: Path) -> None:
    """The TUM RGB-D ground truth of tests/data/real (100 Hz, one tracking gap) at 200 Hz."""
    src = POSES.parent / "real" / "tum_fr1_xyz_groundtruth.txt"
    if not src.exists():
        pytest.skip("not a checkout")
    out = tmp_path / "fr1_200hz.txt"
    r = run("interpolate", str(src), "-o", str(out), "--rate", "200")
    assert r.returncode == 0, r.stderr
    inp, res = tio.read(src), tio.read(out)
    assert len(res) == int((inp.times[-1] - inp.times[0]) * 200) + 1
    line = next(x for x in r.stdout.splitlines() if "interpolation error at the input poses" in x)
    position, orientation = (float(v) for v in line.replace(",", " ").split()[-4:-1:2])
    assert position < 1e-12 and orientation < 1e-12, line
    assert "quality: speed ratio" in r.stdout and "smooth" in r.stdout
    # the output at 200 Hz against the 100 Hz input: equal where the time stamps agree
    common, i_in, i_out = np.intersect1d(np.round(inp.times, 4), np.round(res.times, 4), return_indices=True)
    assert len(common) > 300
    np.testing.assert_allclose(
        res.poses[i_out][:, :3, 3], inp.poses[i_in][:, :3, 3], atol=1e-5
    )  # 0.1 ms of 0.6 m/s


def test_method_and_ends_are_passed_to_the_construction(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    t, P = screw_motion(31)
    src = write_tum(tmp_path / "a.txt", t, P)
    outputs = {}
    for name, extra, shown in [
        ("default", [], "(cubic, not-a-knot ends)"),
        ("natural", ["--ends", "natural"], "(cubic, natural ends)"),
        ("qb", ["--method", "qb"], "(qb)"),
    ]:
        status, out, err = call(
            capsys, "interpolate", str(src), "-o", str(tmp_path / f"{name}.txt"), "--count", "40", *extra
        )
        assert status == 0, err
        assert shown in out, out
        outputs[name] = tio.read(tmp_path / f"{name}.txt").poses
    # three different motions through the same poses
    assert not np.allclose(outputs["natural"], outputs["default"], atol=1e-6)
    assert not np.allclose(outputs["qb"], outputs["default"], atol=1e-6)
    status, _, err = call(
        capsys,
        "interpolate",
        str(src),
        "-o",
        str(tmp_path / "c.txt"),
        "--count",
        "40",
        "--method",
        "qb",
        "--ends",
        "rest",
    )
    assert status == 2 and "--ends is for the cubic construction" in err
    status, _, err = call(
        capsys, "interpolate", str(src), "-o", str(tmp_path / "c.txt"), "--count", "40", "--ends", "periodic"
    )
    assert status == 1 and "cannot build the motion through the poses of" in one_line_error(err)
    assert not (tmp_path / "c.txt").exists()


def test_demo_takes_every_format(tmp_path: Path) -> None:
    if not POSES.exists():
        pytest.skip("not a checkout")
    data = json.loads(POSES.read_text())
    tio.write(tmp_path / "ur5e.tum", np.array(data["poses"]), np.array(data["params"]))
    r = run("demo", "--poses", str(tmp_path / "ur5e.tum"), "--no-plot", module=True)
    assert r.returncode == 0, r.stderr
    assert "all checks passed" in r.stdout
    (tmp_path / "list.json").write_text(json.dumps(data["poses"]))  # a plain list of matrices
    r = run("demo", "--poses", str(tmp_path / "list.json"), "--no-plot", module=True)
    assert r.returncode == 0, r.stderr
    (tmp_path / "bad.npy").write_bytes(b"\x93NUMPY garbage")
    r = run("demo", "--poses", str(tmp_path / "bad.npy"), "--no-plot", module=True)
    assert r.returncode == 1 and "Traceback" not in r.stderr
    assert one_line_error(r.stderr).startswith("python -m study_kinematics: error: ")
    assert "bad.npy: not a readable .npy file" in r.stderr


# --------------------------------------------------------------------------------------------
# In process: help, usage errors, reports


@pytest.mark.parametrize("command", [[], ["interpolate"], ["info"], ["demo"]])
def test_help_of_every_command_has_an_example(capsys: pytest.CaptureFixture[str], command: list[str]) -> None:
    status, out, _ = call(capsys, *command, "--help")
    assert status == 0
    assert "examples:" in out and f"study-kinematics {command[0] if command else 'info'} " in out
    assert "``" not in out  # no reStructuredText markup in the help
    if command == ["demo"]:
        words = " ".join(out.split())
        assert "pick-and-place cycle" in words and "Algorithm 1 loops" in words


def test_version(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = call(capsys, "--version")
    assert status == 0 and out.strip() == f"study-kinematics {sk.__version__}"


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["interpolate", "IN"], "the following arguments are required: -o/--output"),
        (["interpolate", "IN", "-o", "OUT"], "one of the arguments --rate --count --times is required"),
        (["interpolate", "IN", "-o", "OUT", "--rate", "1", "--count", "3"], "not allowed with argument"),
        (["interpolate", "IN", "-o", "OUT", "--rate", "1", "--format", "ply"], "invalid choice: 'ply'"),
        (
            ["interpolate", "IN", "-o", "OUT", "--rate", "1", "--max-speed-ratio", "-3"],
            "expected a number > 0 or 'none'",
        ),
        (
            ["interpolate", "IN", "-o", "OUT", "--rate", "1", "--digits", "20"],
            "expected an integer from 1 to 17",
        ),
        (["frobnicate"], "invalid choice: 'frobnicate'"),
        ([], "the following arguments are required: COMMAND"),
    ],
)
def test_usage_errors_exit_2(capsys: pytest.CaptureFixture[str], args: list[str], message: str) -> None:
    status, _, err = call(capsys, *args)
    assert status == 2 and message in err


def test_usage_errors_found_after_reading_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    t, P = screw_motion(10)
    src = write_tum(tmp_path / "a.txt", t, P)
    status, _, err = call(
        capsys, "interpolate", str(src), "-o", str(tmp_path / "o.dat"), "--count", "5", "--format", "ply"
    )
    assert status == 2
    status, _, err = call(capsys, "interpolate", str(src), "-o", str(tmp_path / "o.txt"), "--rate", "0")
    assert status == 2 and "--rate must be a positive number" in err
    status, _, err = call(capsys, "interpolate", str(src), "-o", str(tmp_path / "o.txt"), "--count", "1")
    assert status == 2 and "--count must be from 2 to 50 million" in err
    status, _, err = call(
        capsys,
        "interpolate",
        str(src),
        "--input-times",
        str(src),
        "-o",
        str(tmp_path / "o.txt"),
        "--rate",
        "5",
    )
    assert status == 2 and "--input-times is for kitti and npy input" in err
    np.save(tmp_path / "p.npy", P)
    status, _, err = call(
        capsys, "interpolate", str(tmp_path / "p.npy"), "-o", str(tmp_path / "o.tum"), "--count", "5"
    )
    assert status == 2 and "has no time stamps and the tum format needs them" in one_line_error(err)
    (tmp_path / "seven.txt").write_text("1 2 3 4 5 6 7\n")
    status, _, err = call(capsys, "info", str(tmp_path / "seven.txt"))
    assert status == 2 and "give --input-format (one of tum, kitti" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "p.npy", "seven.txt"]


def test_the_input_is_not_overwritten_unless_asked(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    t, P = screw_motion(10)
    src = write_tum(tmp_path / "a.txt", t, P)
    before = src.read_text()
    status, _, err = call(capsys, "interpolate", str(src), "-o", str(src), "--count", "30")
    assert status == 2 and "is the input file" in err and "--overwrite-input" in err
    assert src.read_text() == before
    status, _, err = call(
        capsys, "interpolate", str(src), "-o", str(src), "--count", "30", "--overwrite-input"
    )
    assert status == 0, err
    assert len(tio.read(src)) == 30


def test_times_file_for_the_output(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    t, P = screw_motion(31)
    src = write_tum(tmp_path / "a.txt", t, P)
    stamps = tmp_path / "camera.txt"
    stamps.write_text(
        "# camera frames\n" + "\n".join(repr(float(x)) for x in T0 + np.array([0.1, 0.25, 0.5, 0.9])) + "\n"
    )
    status, out, err = call(
        capsys, "interpolate", str(src), "-o", str(tmp_path / "cam.tum"), "--times", str(stamps)
    )
    assert status == 0, err
    assert f"4 poses at the 4 times of {stamps}" in out
    cam = tio.read(tmp_path / "cam.tum")
    np.testing.assert_allclose(cam.times, T0 + np.array([0.1, 0.25, 0.5, 0.9]), rtol=0, atol=1e-6)
    np.testing.assert_allclose(cam.poses[[0, 2]], P[[3, 15]], atol=1e-6)  # 0.1 s and 0.5 s are input times
    # the first and last time stamps of the input are inside the span, whatever their last bit
    stamps.write_text(f"{float(t[0])!r}\n{float(t[-1])!r}\n")
    status, _, err = call(
        capsys, "interpolate", str(src), "-o", str(tmp_path / "ends.tum"), "--times", str(stamps)
    )
    assert status == 0, err
    np.testing.assert_allclose(tio.read(tmp_path / "ends.tum").poses, P[[0, -1]], atol=1e-12)
    stamps.write_text(f"{T0 + 0.5!r}\n{T0 + 0.9!r}\n{T0 + 3.5!r}\n")
    status, _, err = call(
        capsys, "interpolate", str(src), "-o", str(tmp_path / "late.tum"), "--times", str(stamps)
    )
    assert (
        status == 1
        and f"{stamps}, line 3: the time {T0 + 3.5!r} is outside the trajectory's span" in one_line_error(err)
    )
    stamps.write_text(f"{T0 + 0.5!r}\n{T0 + 0.2!r}\n")
    status, _, err = call(
        capsys, "interpolate", str(src), "-o", str(tmp_path / "late.tum"), "--times", str(stamps)
    )
    assert status == 1 and f"{stamps}, line 2: the times must increase" in err
    assert not (tmp_path / "late.tum").exists()


def test_warnings_are_one_line_each_and_verbose_shows_the_traceback(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    t, P = screw_motion(10)
    lines = write_tum(tmp_path / "a.txt", t, P).read_text().splitlines()
    f = lines[3].split()
    f[7] = repr(float(f[7]) * 1.2)  # a quaternion 20 % too long on line 4
    lines[3] = " ".join(f)
    (tmp_path / "a.txt").write_text("\n".join(lines) + "\n")
    status, _, err = call(capsys, "info", str(tmp_path / "a.txt"))
    assert status == 0
    assert (
        err.count("\n") == 1
        and err.startswith("study-kinematics: warning: ")
        and "normalised (line 4;" in err
    )
    status, _, err = call(capsys, "info", str(tmp_path / "missing.txt"))
    assert (
        status == 1
        and one_line_error(err)
        == f"study-kinematics: error: {tmp_path / 'missing.txt'}: No such file or directory"
    )
    status, _, err = call(capsys, "-v", "info", str(tmp_path / "missing.txt"))
    assert status == 1 and "Traceback (most recent call last)" in err
    status, _, err = call(capsys, "info", "-v", str(tmp_path / "missing.txt"))
    assert status == 1 and "Traceback (most recent call last)" in err


def test_info_report(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    t, P = screw_motion(31)
    keep = np.r_[0:10, 14:31]  # a gap of 5 steps (0.167 s) after the 10th pose
    src = write_tum(tmp_path / "a.txt", t[keep], P[keep])
    status, out, err = call(capsys, "info", str(src))
    assert status == 0, err
    assert f"{src}: tum, 27 poses (lines 2-28)" in out
    assert "span 1 s; rate 30 Hz" in out
    assert "gaps: 1 step(s) longer than twice the median; the longest 0.1667 s after line 11" in out
    steps = np.degrees(
        2
        * np.arcsin(
            np.linalg.norm(P[keep][1:, :3, :3] - P[keep][:-1, :3, :3], axis=(1, 2)) / (2 * np.sqrt(2))
        )
    )
    assert f"largest rotation step: {steps.max():.4g} deg, from line 11 to line 12" in out
    assert "image: general (Study's quadric M6)" in out


def test_info_recognises_spherical_and_planar_data(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    n = 12
    R = Rotation.from_rotvec(
        np.outer(np.arange(n), [0.1, 0.25, 0.3]) + np.outer(np.sin(np.arange(n)), [0.2, 0, 0])
    ).as_matrix()
    b, c = np.array([0.3, 0.1, -0.2]), np.array([1.0, 2.0, 3.0])
    S = np.tile(np.eye(4), (n, 1, 1))
    S[:, :3, :3] = R
    S[:, :3, 3] = c - R @ b  # the body point b stays at c
    np.save(tmp_path / "s.npy", S)
    status, out, _ = call(capsys, "info", str(tmp_path / "s.npy"))
    assert status == 0 and "time: no time stamps" in out
    assert "image: spherical: the poses turn about one point (the sphere S^3)" in out
    Rz = Rotation.from_rotvec(np.outer(np.linspace(0, 2, n), [0, 0, 1])).as_matrix()
    Q = np.tile(np.eye(4), (n, 1, 1))
    Q[:, :3, :3] = Rz
    Q[:, :3, 3] = np.column_stack([np.cos(np.arange(n)), np.arange(n) * 0.3, np.full(n, 0.7)])
    np.save(tmp_path / "q.npy", Q)
    status, out, _ = call(capsys, "info", str(tmp_path / "q.npy"))
    assert status == 0 and "image: planar: the poses move in one plane (the cylinder Z^3)" in out


def test_info_on_long_trajectories(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """50,000 poses, turning and only translating: the fits stay small (no N x N matrices)."""
    n = 50_000
    s = np.linspace(0.0, 10.0, n)
    P = np.tile(np.eye(4), (n, 1, 1))
    P[:, :3, 3] = np.column_stack([np.cos(s), np.sin(s), 0.1 * s])
    np.save(tmp_path / "moves.npy", P)
    P[:, :3, :3] = Rotation.from_rotvec(np.outer(s, [0.1, 0.2, 0.3])).as_matrix()
    np.save(tmp_path / "turns.npy", P)
    for name in ("moves.npy", "turns.npy"):
        status, out, err = call(capsys, "info", str(tmp_path / name))
        assert status == 0, err
        assert f"{name}: npy, 50000 poses" in out and "image: " in out


def test_image_residuals() -> None:
    _, P = screw_motion(20)
    sphere, planar = cli._image_residuals(P)
    assert sphere > 1e-3 and planar > 1e-3
    Q = P.copy()
    Q[:, :3, 3] = 0.0  # pure rotations about the origin
    assert cli._image_residuals(Q)[0] < 1e-12


def test_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("matplotlib")
    t, P = screw_motion(31)
    src = write_tum(tmp_path / "a.txt", t, P)
    status, out, err = call(
        capsys,
        "interpolate",
        str(src),
        "-o",
        str(tmp_path / "b.txt"),
        "--rate",
        "60",
        "--plot",
        str(tmp_path / "m.png"),
    )
    assert status == 0, err
    assert (tmp_path / "m.png").read_bytes().startswith(PNG)
    assert f"picture written to {tmp_path / 'm.png'}" in out


def test_plot_without_matplotlib_is_a_clear_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    t, P = screw_motion(10)
    src = write_tum(tmp_path / "a.txt", t, P)
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib raises ImportError
    monkeypatch.delitem(sys.modules, "study_kinematics.plot", raising=False)
    monkeypatch.delattr(sk, "plot", raising=False)
    status, _, err = call(
        capsys,
        "interpolate",
        str(src),
        "-o",
        str(tmp_path / "b.txt"),
        "--rate",
        "60",
        "--plot",
        str(tmp_path / "m.png"),
    )
    assert status == 1 and "--plot needs matplotlib" in err and "pip install 'study-kinematics[plot]'" in err
    assert not (tmp_path / "b.txt").exists()


def test_a_saved_motion_is_evaluated_as_saved(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    t, P = screw_motion(9)
    m = sk.MotionSpline(P, t - t[0])
    (tmp_path / "m.json").write_text(m.to_json())
    status, out, err = call(
        capsys, "interpolate", str(tmp_path / "m.json"), "-o", str(tmp_path / "o.json"), "--count", "17"
    )
    assert status == 0, err
    assert "motion: the saved motion" in out
    back = tio.read(tmp_path / "o.json")
    assert (
        back.format == "json" and back.description == "17 poses of a cubic motion through the poses of m.json"
    )
    np.testing.assert_array_equal(back.poses, m.matrices(np.linspace(*m.parameter_range, 17)))
    status, out, err = call(
        capsys,
        "interpolate",
        str(tmp_path / "m.json"),
        "-o",
        str(tmp_path / "n.json"),
        "--count",
        "3",
        "--format",
        "motion",
    )
    assert status == 0, err
    assert sk.MotionSpline.from_json((tmp_path / "n.json").read_text()).to_json() == m.to_json()


# --------------------------------------------------------------------------------------------
# The progress bar


class FakeTerminal(stdio.StringIO):
    def __init__(self, tty: bool) -> None:
        super().__init__()
        self.tty = tty

    def isatty(self) -> bool:
        return self.tty


def test_progress_bar_only_on_a_terminal_and_after_the_delay() -> None:
    term = FakeTerminal(True)
    with cli.ProgressBar("writing", term, delay=0.0) as bar:
        bar(50, 100)
    text = term.getvalue()
    assert "\rwriting [###############...............]  50%" in text
    assert text.endswith("\r")  # the line is cleared afterwards
    quick = FakeTerminal(True)
    with cli.ProgressBar("writing", quick, delay=60.0) as bar:
        bar(50, 100)
    assert quick.getvalue() == ""  # work shorter than the delay draws nothing
    piped = FakeTerminal(False)
    with cli.ProgressBar("writing", piped, delay=0.0) as bar:
        bar(50, 100)
    assert piped.getvalue() == ""


@pytest.mark.parametrize("tty", [True, False])
def test_the_command_draws_progress_only_on_a_terminal(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, tty: bool
) -> None:
    t, P = screw_motion(61)
    src = write_tum(tmp_path / "a.txt", t, P)
    monkeypatch.setattr(cli, "PROGRESS_DELAY", 0.0)  # as if every step took over a second
    err = FakeTerminal(tty)
    monkeypatch.setattr(sys, "stderr", err)
    assert cli.main(["interpolate", str(src), "-o", str(tmp_path / "b.txt"), "--rate", "200000"]) == 0
    if tty:
        assert "\rwriting b.txt [" in err.getvalue() and "100%" in err.getvalue()
    else:
        assert err.getvalue() == ""
