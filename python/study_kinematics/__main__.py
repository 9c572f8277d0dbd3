"""``python -m study_kinematics``: the command line of :mod:`study_kinematics.cli`.

The same as the installed ``study-kinematics`` command: ``interpolate`` (resample a trajectory
file through a spline motion), ``info`` (describe a trajectory file) and ``demo`` (interpolate
the shipped UR5e pick-and-place cycle, check the motion and draw it). ``python -m study_kinematics --help``
lists the options.
"""

from __future__ import annotations

from .cli import load_poses, main

__all__ = ["load_poses", "main"]

if __name__ == "__main__":
    raise SystemExit(main(prog="python -m study_kinematics"))
