"""The documentation: the user guide's examples run as written, the Sphinx site (API
reference from the docstrings) builds without a single warning, and nothing in the
package or README points outside the repository."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def python_blocks(markdown: str) -> list[str]:
    """The fenced ```python blocks of a Markdown text, in order."""
    return re.findall(r"^```python\n(.*?)^```", markdown, flags=re.S | re.M)


def test_python_blocks_are_found():
    text = "intro\n```python\nx = 1\n```\ntext\n```bash\nls\n```\n```python\ny = x\n```\n"
    assert python_blocks(text) == ["x = 1\n", "y = x\n"]


def test_user_guide_examples_run(tmp_path, monkeypatch):
    """Every example of docs/guide.md, in order, in one namespace, in an empty directory;
    their asserts check the numbers the text states."""
    blocks = python_blocks((DOCS / "guide.md").read_text())
    assert len(blocks) >= 6
    monkeypatch.chdir(tmp_path)
    namespace: dict = {"__name__": "__guide__"}
    for number, block in enumerate(blocks, 1):
        code = compile(block, f"docs/guide.md block {number}", "exec")
        exec(code, namespace)  # the guide is our own text
    for name in ("crawl.nc", "crawl.png", "agar_and_water.png", "k_fit.png"):
        assert (tmp_path / name).stat().st_size > 0, name


@pytest.mark.filterwarnings("ignore:The mapping interface for autodoc options")  # Sphinx's own
def test_sphinx_site_builds_without_warnings(tmp_path):
    """The whole site, API reference included, with warnings turned into errors."""
    sphinx_build = pytest.importorskip("sphinx.cmd.build")
    status = sphinx_build.build_main(
        ["-W", "--keep-going", "-q", "-E", "-b", "html", str(DOCS), str(tmp_path / "html")]
    )
    assert status == 0
    api = (tmp_path / "html" / "api.html").read_text()
    for documented in ("solve_shapes", "estimate_k", "simulate_worm", "banded_lu"):
        assert documented in api, documented


def test_package_and_readme_do_not_point_outside_the_repository():
    """Docs live in docs/: no module or README line cites the development inputs
    (DESIGN.md, shared/specs) that do not ship with the package; only the test data
    folder may be named."""
    texts = {p: p.read_text() for p in (ROOT / "src").rglob("*.py")}
    texts[ROOT / "README.md"] = (ROOT / "README.md").read_text()
    offenders = [
        str(path.relative_to(ROOT))
        for path, text in texts.items()
        if re.search(r"DESIGN\.md|shared/specs", text)
    ]
    assert offenders == []
