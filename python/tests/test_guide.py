"""The user guide cannot rot: every Python block of docs/*.md (and of the README) runs, every
figure is redrawn by docs/make_figures.py, and every picture, example and doc-test the guide
refers to exists.

The guide's Rust blocks are doc-tests of study-core (``UserGuide`` in crates/study-core/src/
lib.rs, run by ``cargo test -p study-core --features serde``).
"""

from __future__ import annotations

import re
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import REPO

DOCS = REPO / "docs"
README = REPO / "README.md"

pytestmark = pytest.mark.skipif(not (DOCS / "guide.md").exists(), reason="needs the checkout")

FENCE = re.compile(r"^```(\w*)\n(.*?)^```", flags=re.S | re.M)
IMAGE = re.compile(r"!\[[^\]]*\]\(([^)]+\.png)\)")
# The README is also the long description on PyPI, where relative links break: it links to the
# repository's files by these absolute addresses.
BLOB = "https://github.com/study-kinematics/study/blob/main/"
RAW = "https://raw.githubusercontent.com/study-kinematics/study/main/"


def repo_relative(text: str) -> str:
    """``text`` with the repository's absolute addresses written as paths from its root."""
    return text.replace(BLOB, "").replace(RAW, "")


def blocks(path: Path, lang: str) -> list[str]:
    return [body for tag, body in FENCE.findall(path.read_text(encoding="utf-8")) if tag == lang]


def pages() -> list[Path]:
    return sorted(DOCS.glob("*.md"))


def run_blocks(path: Path, monkeypatch: pytest.MonkeyPatch) -> int:
    """Execute the Python blocks of ``path`` in order in one namespace, from the repository's
    root (where the guide tells the reader to start Python)."""
    monkeypatch.chdir(REPO)
    namespace: dict[str, object] = {"__name__": f"guide:{path.name}"}
    code = blocks(path, "python")
    for k, body in enumerate(code):
        exec(compile(body, f"{path.name}, python block {k + 1}", "exec"), namespace)
    return len(code)


@pytest.mark.parametrize("page", pages(), ids=lambda p: p.name)
def test_python_blocks_of_the_docs_run(page: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    run_blocks(page, monkeypatch)


def sections(path: Path) -> list[tuple[str, str]]:
    """The ``## `` sections of a page: (title, text)."""
    parts = re.split(r"\n(?=## )", path.read_text(encoding="utf-8"))
    return [(p.split("\n", 1)[0], p) for p in parts[1:]]


@pytest.mark.parametrize("title", [t for t, _ in sections(DOCS / "guide.md")], ids=lambda t: t.split(".")[0][3:])
def test_each_section_of_the_guide_runs_on_its_own(
    title: str, monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A reader can paste one section: its blocks run in a fresh namespace, from any folder
    (only a section that reads the repository's real trajectories needs its root)."""
    text = dict(sections(DOCS / "guide.md"))[title]
    code = [body for tag, body in FENCE.findall(text) if tag == "python"]
    monkeypatch.chdir(REPO if "tests/data/real" in text else tmp_path)
    namespace: dict[str, object] = {"__name__": "guide-section"}
    for k, body in enumerate(code):
        exec(compile(body, f"{title}, python block {k + 1}", "exec"), namespace)


def test_the_guide_has_its_examples(monkeypatch: pytest.MonkeyPatch) -> None:
    guide = DOCS / "guide.md"
    assert len(blocks(guide, "python")) >= 12
    assert len(blocks(guide, "rust")) >= 2
    # No indented code blocks: rustdoc would take them for Rust doc-tests.
    text = FENCE.sub("", guide.read_text(encoding="utf-8"))
    assert not re.search(r"\n\n    \S", text)


def test_readme_python_block_runs(monkeypatch: pytest.MonkeyPatch) -> None:
    assert run_blocks(README, monkeypatch) >= 1


def test_rust_blocks_of_the_guide_are_doctests() -> None:
    lib = (REPO / "crates" / "study-core" / "src" / "lib.rs").read_text(encoding="utf-8")
    assert 'include_str!("../docs/guide.md")' in lib
    # A link inside the crate, so that the packaged crate carries the guide.
    link = REPO / "crates" / "study-core" / "docs" / "guide.md"
    assert link.resolve() == (DOCS / "guide.md").resolve()


def test_referenced_examples_exist() -> None:
    for page in [*pages(), README]:
        for name in re.findall(r"--example\s+(\w+)", page.read_text(encoding="utf-8")):
            assert (REPO / "crates" / "study-core" / "examples" / f"{name}.rs").exists(), (page.name, name)


def figure_names() -> list[str]:
    sys.path.insert(0, str(DOCS))
    try:
        import make_figures
    finally:
        sys.path.remove(str(DOCS))
    return list(make_figures.FIGURES)


def test_every_picture_exists_and_comes_from_the_script() -> None:
    made = set(figure_names())
    committed = {p.name for p in (DOCS / "figures").glob("*.png")}
    assert made == committed, "run python docs/make_figures.py and commit docs/figures"
    used = set()
    for page in pages():
        for link in IMAGE.findall(page.read_text(encoding="utf-8")):
            assert (page.parent / link).exists(), (page.name, link)
            used.add(Path(link).name)
    readme_links = IMAGE.findall(repo_relative(README.read_text(encoding="utf-8")))
    assert readme_links and all((REPO / link).exists() for link in readme_links)
    assert used == made, "every figure is shown in the guide"


def test_figure_script_draws_every_figure(tmp_path: Path) -> None:
    start = time.perf_counter()
    r = subprocess.run(
        [sys.executable, str(DOCS / "make_figures.py"), str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    elapsed = time.perf_counter() - start
    assert r.returncode == 0, r.stdout + r.stderr
    assert elapsed < 30, f"the figures took {elapsed:.1f} s"
    for name in figure_names():
        data = (tmp_path / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000, name


def slug(heading: str) -> str:
    """GitHub's anchor of an ASCII heading: lower case, punctuation dropped, spaces to hyphens."""
    return re.sub(r"[^a-z0-9 -]", "", heading.strip().lower()).replace(" ", "-")


def test_links_to_sections_resolve() -> None:
    anchors = {
        page.name: {slug(h) for h in re.findall(r"^#+ (.+)$", FENCE.sub("", page.read_text(encoding="utf-8")), flags=re.M)}
        for page in pages()
    }
    for page in [*pages(), README]:
        text = page.read_text(encoding="utf-8")
        if page == README:
            text = repo_relative(text)
        for target, anchor in re.findall(r"\]\(([\w./-]*)#([\w-]+)\)", text):
            name = Path(target).name if target else page.name
            assert anchor in anchors[name], (page.name, target, anchor)


def test_readme_links_are_absolute() -> None:
    """PyPI renders the README without the repository: every link and picture must be an
    absolute address (or an anchor of the README), and the repository's files it names exist."""
    text = FENCE.sub("", README.read_text(encoding="utf-8"))
    for target in re.findall(r"\]\(([^)\s]+)\)", text):
        assert target.startswith(("https://", "#")), f"relative link in README.md: {target}"
        if target.startswith((BLOB, RAW)):
            path = repo_relative(target).split("#")[0]
            assert (REPO / path).exists(), f"README.md links to a missing file: {target}"
