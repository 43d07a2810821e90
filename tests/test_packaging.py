"""Project basics: version in one place, lazy layers, a wheel that installs and runs."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_version_is_single_sourced():
    import undulate
    from undulate._version import __version__

    assert undulate.__version__ == __version__
    assert f"version = {__version__}" not in (ROOT / "pyproject.toml").read_text()
    assert f"version: {__version__}" in (ROOT / "CITATION.cff").read_text()
    assert f"## {__version__}" in (ROOT / "CHANGELOG.md").read_text()


def test_layers_load_lazily_as_attributes():
    code = (
        "import sys, undulate\n"
        "assert 'undulate.io' not in sys.modules\n"
        "assert callable(undulate.io.read_recording)\n"
        "assert 'undulate.io' in sys.modules\n"
        "print(sorted(set(undulate.SUBMODULES) - set(dir(undulate))))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
    import undulate

    with pytest.raises(AttributeError):
        undulate.nothing_here


def test_no_module_points_outside_the_repository():
    offenders = [
        str(p.relative_to(ROOT))
        for p in (ROOT / "src").rglob("*.py")
        if "shared/specs" in p.read_text() or "DESIGN.md" in p.read_text()
    ]
    assert offenders == []
    assert "shared/specs" not in (ROOT / "README.md").read_text()


@pytest.mark.slow
def test_wheel_builds_ships_its_files_and_runs(tmp_path):
    subprocess.run(
        [sys.executable, "-m", "build", "--wheel", "--outdir", str(tmp_path), str(ROOT)],
        check=True,
        capture_output=True,
    )
    (wheel,) = tmp_path.glob("undulate-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    assert "undulate/py.typed" in names
    assert any(n.endswith(".dist-info/licenses/LICENSE") for n in names)
    entry = next(n for n in names if n.endswith("entry_points.txt"))
    assert "undulate = undulate.cli:main" in zipfile.ZipFile(wheel).read(entry).decode()
    target = tmp_path / "site"
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "--no-deps", "--target", str(target), str(wheel)],
        check=True,
        capture_output=True,
    )
    out = subprocess.run(
        [sys.executable, "-m", "undulate", "--help"],
        capture_output=True,
        text=True,
        env={"PYTHONPATH": str(target), "PATH": "/usr/bin:/bin"},
        cwd=tmp_path,
        check=True,
    )
    assert "simulate" in out.stdout
    version = subprocess.run(
        [sys.executable, "-c", "import undulate; print(undulate.__file__)"],
        capture_output=True,
        text=True,
        env={"PYTHONPATH": str(target)},
        cwd=tmp_path,
        check=True,
    )
    assert str(target) in version.stdout
