"""Sphinx configuration of quatdyn's documentation site (`make docs`; HTML in docs/_build/html).

The build is offline: intersphinx is on only when QUATDYN_DOCS_INTERSPHINX=1 (its inventories come from the
network), the notebooks are executed here, the gallery's figures are made here, and plotly.js is served from
_static instead of a CDN.
"""

from __future__ import annotations

import os
import pathlib
import shutil
from typing import Any

import plotly
import plotly.io as pio
from plotly.io.base_renderers import MimetypeRenderer

import quatdyn

DOCS = pathlib.Path(__file__).resolve().parent
ROOT = DOCS.parent

project = "quatdyn"
author = "the quatdyn developers"
copyright = "2026, the quatdyn developers"
release = quatdyn.__version__
version = ".".join(release.split(".")[:2])

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.intersphinx",
    "numpydoc",
    "myst_nb",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
root_doc = "index"
# sphinx-gallery writes each example as a notebook too: not a source page of its own
exclude_patterns = ["_build", "**.ipynb_checkpoints", "auto_examples/*.ipynb"]
templates_path = ["_templates"]

autosummary_generate = True
autosummary_imported_members = True
autodoc_typehints = "signature"
# the package's annotations are strings (from __future__ import annotations): show the aliases, not their expansions
autodoc_type_aliases = {"ArrayLike": "numpy.typing.ArrayLike", "F64": "numpy.ndarray", "Any": "Any"}
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_xref_param_type = False

myst_enable_extensions = ["colon_fence", "deflist"]
myst_heading_anchors = 3
# the notebooks carry no outputs in git: they run at every build (python/tests/test_notebooks.py runs them too)
nb_execution_mode = "force"
nb_execution_timeout = 300
nb_execution_raise_on_error = True

if os.environ.get("QUATDYN_DOCS_INTERSPHINX") == "1":
    intersphinx_mapping = {
        "python": ("https://docs.python.org/3", None),
        "numpy": ("https://numpy.org/doc/stable", None),
        "scipy": ("https://docs.scipy.org/doc/scipy", None),
        "pandas": ("https://pandas.pydata.org/docs", None),
        "dask": ("https://docs.dask.org/en/stable", None),
    }
else:
    intersphinx_mapping = {}

sphinx_gallery_conf = {
    "examples_dirs": str(ROOT / "examples" / "gallery"),
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    # the last expression of a block shows itself: a plotly figure inline, a DataFrame as its table
    "capture_repr": ("_repr_html_", "__repr__"),
    "image_scrapers": ("matplotlib",),
    "matplotlib_animations": False,
    "show_memory": False,
    "show_signature": False,
    # its pages load DataTables from a CDN; the site must open offline
    "write_computation_times": False,
}

html_theme = "pydata_sphinx_theme"
html_title = f"quatdyn {release}"
html_static_path = ["_static"]
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "footer_start": ["copyright"],
    "footer_end": [],
    "secondary_sidebar_items": ["page-toc"],
}
html_context = {"default_mode": "light"}  # an empty mode is logged as an error by the theme
html_sidebars = {"index": [], "getting-started": []}



def _copy_if_changed(src: pathlib.Path, dst: pathlib.Path) -> None:
    dst.parent.mkdir(exist_ok=True)
    if not dst.exists() or dst.read_bytes() != src.read_bytes():
        shutil.copyfile(src, dst)


# what the site needs from outside docs/: the notebooks (run at each build) and plotly's own plotly.min.js
for _nb in sorted((ROOT / "examples" / "notebooks").glob("*.ipynb")):
    _copy_if_changed(_nb, DOCS / "notebooks" / _nb.name)
_copy_if_changed(pathlib.Path(plotly.__file__).parent / "package_data" / "plotly.min.js",
                 DOCS / "_static" / "plotly.min.js")


class _OfflineHtml(MimetypeRenderer):  # type: ignore[misc]
    """A figure as a <div> and its script, for a page that loads plotly.js itself: plotly's own sphinx-gallery
    renderer would load plotly.js and MathJax from their CDNs."""

    def to_mimebundle(self, fig_dict: dict) -> dict:
        html = pio.to_html(fig_dict, full_html=False, include_plotlyjs=False, include_mathjax=False,
                           default_width="100%", default_height=560, validate=False)
        return {"text/html": html}


pio.renderers["quatdyn_docs"] = _OfflineHtml()
pio.renderers.default = "quatdyn_docs"


def _plotly_where_used(app: Any, pagename: str, templatename: str, context: dict, doctree: Any) -> None:
    """plotly.js (4.8 MB) only on the pages that hold a figure."""
    if "Plotly.newPlot" in context.get("body", ""):
        app.add_js_file("plotly.min.js")


def setup(app: Any) -> None:
    app.connect("html-page-context", _plotly_where_used)
