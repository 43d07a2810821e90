"""Sphinx configuration: the user guide, architecture and model notes (Markdown, MyST)
and an API reference generated from the NumPy/Google-style docstrings.

Build: ``python -m sphinx -W -b html docs docs/_build/html`` (tests/test_docs.py builds it
with warnings as errors)."""

from undulate import __version__

project = "undulate"
author = "The undulate developers"
copyright = "2026, the undulate developers"  # noqa: A001
release = version = __version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "myst_parser",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "derivations"]
myst_heading_anchors = 3

autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": False}
autodoc_member_order = "bysource"
autodoc_typehints = "description"
napoleon_google_docstring = True
napoleon_numpy_docstring = True
napoleon_use_rtype = False
napoleon_use_ivar = True  # dataclass fields are members already: no duplicate entries

html_theme = "alabaster"
html_title = f"undulate {release}"
