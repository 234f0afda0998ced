"""Sphinx configuration of the boomrisk documentation (make docs).

Offline by design: no intersphinx (no network at build time), every page and example from this
repository. Warnings are errors (make docs passes -W). numpydoc validation scope: GL08 (a public
object without a docstring) on the objects the API reference lists; and every public function of
``boomrisk.physics`` and ``boomrisk.study`` has its Parameters and Returns sections (``_docstrings.py``).
"""

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))
sys.path.insert(0, str(Path(__file__).parent))
os.environ.setdefault("MPLBACKEND", "Agg")

from _generate import generate_pages  # noqa: E402

import boomrisk  # noqa: E402

project = "boomrisk"
author = "the boomrisk developers"
copyright = "2026, the boomrisk developers"
release = version = boomrisk.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "sphinx_gallery.gen_gallery",
    "myst_parser",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "examples/README.rst", "**/GALLERY_HEADER.rst"]
myst_enable_extensions = ["dollarmath"]
myst_heading_anchors = 3

autosummary_generate = True
autodoc_default_options = {"members": True, "undoc-members": False}
numpydoc_show_class_members = False
numpydoc_validation_checks = {"GL08"}
# A dataclass field with a default is a class attribute whose doc is its ``#:`` comment, which autodoc shows and
# numpydoc's GL08 check does not read.
numpydoc_validation_exclude = {r"\.__init__$", r"\.NumericTable\.(lines|source)$"}
# A References section lists sources without citing them inline (the project's style).
suppress_warnings = ["ref.citation"]
numpydoc_xref_param_type = False

html_theme = "pydata_sphinx_theme"
html_title = f"boomrisk {release}"
html_static_path = ["_static"]
html_theme_options = {"navigation_with_keys": False, "show_toc_level": 2}

sphinx_gallery_conf = {
    "examples_dirs": "examples",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "within_subsection_order": "FileNameSortKey",
    "download_all_examples": False,
    "reset_modules": ("matplotlib",),
    "remove_config_comments": True,
}

generate_pages(ROOT, Path(__file__).parent)


def _check_sections(app):
    """A public physics or study function without its Parameters or Returns section: a warning (an error with -W)."""
    from _docstrings import missing_sections
    from sphinx.util import logging

    logger = logging.getLogger("boomrisk.docstrings")
    for line in missing_sections():
        logger.warning(f"[docstrings] {line}")


def setup(app):
    app.connect("builder-inited", _check_sections)
