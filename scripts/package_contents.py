"""What the published packages must contain, checked against the built archives.

Called by scripts/check-packages.sh (standard library only, Python 3.11+):

    python3 scripts/package_contents.py crate  ARCHIVE.crate   # the study-core crate
    python3 scripts/package_contents.py sdist  ARCHIVE.tar.gz  # the study-kinematics sdist
    python3 scripts/package_contents.py wheel  ARCHIVE.whl     # the study-kinematics wheel
    python3 scripts/package_contents.py readme                 # README renders outside the repo
    python3 scripts/package_contents.py scripts                # [project.scripts], one a line
    python3 scripts/package_contents.py maturin                # maturin's requirement (pyproject)

The expected files come from the source tree, not from a second hand-kept list: every Rust
file of the crate, every file its sources read at compile time (``include_str!``,
``include_bytes!``) or by ``CARGO_MANIFEST_DIR`` paths, the fuzz regressions the tests replay,
every file of the Python package (sources, ``.pyi`` stubs, ``py.typed``, data), the license
files and the READMEs. A missing file fails with its name and who needs it; so does a file or
an archive too large (large data must stay out of the packages).
"""

from __future__ import annotations

import os
import re
import sys
import tarfile
import tomllib
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CRATE = ROOT / "crates" / "study-core"
BINDING = ROOT / "crates" / "study-py"
PYPKG = ROOT / "python" / "study_kinematics"

LICENSES = ["LICENSE-MIT", "LICENSE-APACHE"]
# Ceilings: the crate and the sdist hold code and small test data only.
MAX_FILE = 256 * 1024
MAX_ARCHIVE = {"crate": 1024 * 1024, "sdist": 1536 * 1024, "wheel": 4 * 1024 * 1024}

INCLUDE = re.compile(r'include_(?:str|bytes)!\(\s*"([^"]+)"\s*\)')
MANIFEST_PATH = re.compile(r'env!\("CARGO_MANIFEST_DIR"\)\s*,\s*"/([^"]+)"')
# Paths joined to CARGO_MANIFEST_DIR at run time, e.g. `.join("tests/fuzz-regressions")`.
MANIFEST_JOIN = re.compile(r'CARGO_MANIFEST_DIR"\)\)\s*\.join\("([^"]+)"\)')
# Paths written by examples (outputs, not inputs): not required in the package.
OUTPUTS = {"tests/vectors", "examples/data/motion_data.rs"}


def fail(messages: list[str]) -> None:
    for m in messages:
        print(f"check-packages: {m}", file=sys.stderr)
    sys.exit(1)


def files_under(path: Path) -> list[Path]:
    """Files below ``path`` (links followed, as cargo does), without caches and build output."""
    skip = {"__pycache__", ".mypy_cache", ".pytest_cache"}
    out = []
    for folder, dirs, names in os.walk(path, followlinks=True):
        dirs[:] = [d for d in dirs if d not in skip]
        out += [Path(folder, n) for n in names if Path(n).suffix not in {".so", ".pyd", ".pyc"}]
    return sorted(out)


def crate_needs() -> dict[str, str]:
    """Path in the crate -> why it is needed."""
    need = {"Cargo.toml": "the manifest", "README.md": "the manifest's readme",
            "CHANGELOG.md": "the release notes"}
    need.update({name: "the license" for name in LICENSES})
    sources = [p for d in ("src", "tests", "examples") for p in files_under(CRATE / d)
               if p.suffix == ".rs"]
    for p in sources:
        rel = p.relative_to(CRATE).as_posix()
        need.setdefault(rel, "a source file")
    for p in files_under(CRATE / "tests"):
        if p.name.endswith(".proptest-regressions"):
            need[p.relative_to(CRATE).as_posix()] = "proptest's saved failures"
    for p in sources:
        rel = p.relative_to(CRATE).as_posix()
        text = p.read_text(encoding="utf-8")
        for target in INCLUDE.findall(text):
            need.setdefault(Path(os.path.relpath(p.parent / target, CRATE)).as_posix(), f"read by {rel}")
        for target in MANIFEST_PATH.findall(text) + MANIFEST_JOIN.findall(text):
            target = Path(os.path.normpath(target)).as_posix()
            if target in OUTPUTS:
                continue
            full = CRATE / target
            for f in files_under(full) if full.is_dir() else [full]:
                if f.name != ".gitkeep":
                    need.setdefault(f.relative_to(CRATE).as_posix(), f"read by {rel}")
    return need


def members(archive: Path) -> dict[str, int]:
    """Member path (without the top folder for tar archives) -> size."""
    if archive.suffix == ".whl":
        with zipfile.ZipFile(archive) as z:
            return {i.filename: i.file_size for i in z.infolist() if not i.is_dir()}
    with tarfile.open(archive) as t:
        return {m.name.split("/", 1)[1]: m.size for m in t.getmembers() if m.isfile()}


def check_sizes(kind: str, archive: Path, have: dict[str, int]) -> list[str]:
    errors = [f"{kind} {archive.name}: {name} is {size // 1024} KiB (more than "
              f"{MAX_FILE // 1024} KiB: large data stays out of the packages)"
              for name, size in have.items() if size > MAX_FILE and not name.endswith(".so")]
    size = archive.stat().st_size
    if size > MAX_ARCHIVE[kind]:
        errors.append(f"{kind} {archive.name} is {size // 1024} KiB (ceiling "
                      f"{MAX_ARCHIVE[kind] // 1024} KiB): what made it grow?")
    return errors


def missing(kind: str, archive: Path, have: dict[str, int], need: dict[str, str]) -> list[str]:
    return [f"{kind} {archive.name} is missing {name} ({why})"
            for name, why in sorted(need.items()) if name not in have]


def python_needs(prefix: str) -> dict[str, str]:
    need = {}
    for p in files_under(PYPKG):
        rel = p.relative_to(PYPKG.parent).as_posix()
        why = {".pyi": "the type stubs", ".typed": "the PEP 561 marker"}.get(p.suffix, "package file")
        need[prefix + rel] = why
    for name in ("__init__.py", "_core.pyi", "py.typed"):
        if prefix + f"study_kinematics/{name}" not in need:
            need[prefix + f"study_kinematics/{name}"] = "the package (absent from the source tree!)"
    return need


def project_scripts() -> dict[str, str]:
    data = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    return data.get("project", {}).get("scripts", {})


def check_scripts_exist() -> list[str]:
    errors = []
    for name, target in project_scripts().items():
        module = target.split(":")[0].split(".")
        path = ROOT / "python" / Path(*module)
        if not (path.with_suffix(".py").is_file() or (path / "__init__.py").is_file()):
            errors.append(f"pyproject.toml declares the command {name} = {target!r}, but "
                          f"python/{'/'.join(module)}.py does not exist")
    return errors


def crate(archive: Path) -> None:
    have = members(archive)
    fail_if(missing("crate", archive, have, crate_needs()) + check_sizes("crate", archive, have))


def sdist(archive: Path) -> None:
    have = members(archive)
    need = {"PKG-INFO": "the metadata", "pyproject.toml": "the build", "README.md": "the long description",
            "Cargo.toml": "the workspace", "Cargo.lock": "the locked dependencies"}
    need.update({name: "the license" for name in LICENSES})
    need.update({f"crates/study-core/{k}": v for k, v in crate_needs().items()})
    need["crates/study-py/Cargo.toml"] = "the binding's manifest"
    for p in files_under(BINDING / "src"):
        need[p.relative_to(ROOT).as_posix()] = "the binding's source"
    need.update(python_needs("python/"))
    errors = missing("sdist", archive, have, need) + check_sizes("sdist", archive, have)
    fail_if(errors + check_scripts_exist())


def wheel(archive: Path) -> None:
    have = members(archive)
    name = archive.name
    errors = []
    if "-cp311-abi3-" not in name:
        errors.append(f"wheel {name}: expected the cp311-abi3 tag (one wheel for CPython 3.11+)")
    dist_info = name.split("-")[0] + "-" + name.split("-")[1] + ".dist-info/"
    need = python_needs("")
    need[f"{dist_info}METADATA"] = "the metadata"
    need.update({f"{dist_info}licenses/{n}": "the license" for n in LICENSES})
    if project_scripts():
        need[f"{dist_info}entry_points.txt"] = "the commands of [project.scripts]"
    errors += missing("wheel", archive, have, need)
    if not any(re.fullmatch(r"study_kinematics/_core\.abi3\.so", m) for m in have):
        errors.append(f"wheel {name} is missing study_kinematics/_core.abi3.so (the extension)")
    fail_if(errors + check_sizes("wheel", archive, have) + check_scripts_exist())


def readme() -> None:
    """PyPI and crates.io render the READMEs without the repository: links must be absolute."""
    fence = re.compile(r"^```.*?^```", flags=re.S | re.M)
    errors = []
    for path in (ROOT / "README.md", CRATE / "README.md"):
        text = fence.sub("", path.read_text(encoding="utf-8"))
        for target in re.findall(r"\]\(([^)\s]+)\)", text) + re.findall(r'src="([^"]+)"', text):
            if not target.startswith(("https://", "http://", "#", "mailto:")):
                errors.append(f"{path.relative_to(ROOT)} has the relative link {target!r}, which "
                              "breaks on PyPI/crates.io: link to the repository's address")
    fail_if(errors)


def fail_if(errors: list[str]) -> None:
    if errors:
        fail(errors)


if __name__ == "__main__":
    kind, *args = sys.argv[1:]
    if kind == "maturin":
        data = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
        print(next(r for r in data["build-system"]["requires"] if r.startswith("maturin")))
    elif kind == "scripts":
        print("\n".join(project_scripts()))
    elif kind == "readme":
        readme()
    else:
        {"crate": crate, "sdist": sdist, "wheel": wheel}[kind](Path(args[0]))
