"""The documentation site (docs/, `make docs`): the API reference against the package's public names, every
public docstring with an example, and the built site in headless Chromium with no network.

`make test` builds the site first and passes its directory in QUATDYN_DOCS_HTML; run alone, the tests that
need the built site build it into a temporary directory (about half a minute).
"""

from __future__ import annotations

import importlib
import inspect
import os
import pathlib
import pkgutil
import re
import subprocess
import sys
import types
from typing import Any

import pytest

import quatdyn

ROOT = pathlib.Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
API = DOCS / "api"
OUT = ROOT / "out" / "docs-test"


def public_modules() -> list[str]:
    """quatdyn and each of its modules whose name does not start with an underscore."""
    names = ["quatdyn"]
    for info in pkgutil.iter_modules(quatdyn.__path__):
        if not info.name.startswith("_"):
            names.append(f"quatdyn.{info.name}")
    return sorted(names)


def documented() -> dict[str, list[str]]:
    """Per API page: its module (``.. currentmodule::``) and the names its autosummary tables list."""
    out: dict[str, list[str]] = {}
    for page in sorted(API.glob("*.rst")):
        if page.name == "index.rst":
            continue
        text = page.read_text()
        module = re.search(r"^\.\. currentmodule:: (\S+)$", text, re.M)
        assert module, f"{page.name} names no module"
        names: list[str] = []
        for block in re.finditer(r"^\.\. autosummary::\n((?:   .*\n|\n)+)", text, re.M):
            names += [ln.strip() for ln in block.group(1).splitlines()
                      if ln.strip() and not ln.strip().startswith(":")]
        out[module.group(1)] = names
    return out




def _api_objects() -> list[tuple[str, Any]]:
    """(qualified name, object) of each object the API pages document, once (the first page naming it)."""
    seen: dict[int, tuple[str, Any]] = {}
    for module, names in documented().items():
        mod = importlib.import_module(module)
        for name in names:
            assert hasattr(mod, name), f"the API reference lists {module}.{name}, which does not exist"
            obj = getattr(mod, name)
            seen.setdefault(id(obj), (f"{module}.{name}", obj))
    return list(seen.values())


def test_every_public_module_has_an_api_page() -> None:
    pages = set(documented())
    assert pages == set(public_modules()), (
        f"modules without a page: {sorted(set(public_modules()) - pages)}; pages of no module: "
        f"{sorted(pages - set(public_modules()))}")
    toctree = (API / "index.rst").read_text()
    for module in pages:
        stem = "quatdyn" if module == "quatdyn" else module.split(".", 1)[1]
        assert re.search(rf"^   {stem}$", toctree, re.M), f"api/index.rst does not list {stem}"


@pytest.mark.parametrize("module", public_modules())
def test_api_reference_covers_dir(module: str) -> None:
    """Every public name of the module (dir() without underscores) is in its __all__ or imported from
    elsewhere, and every name in __all__ is documented: on this module's page, or, when it is re-exported
    (quatdyn's exceptions), on the page of the module that defines it."""
    mod = importlib.import_module(module)
    assert hasattr(mod, "__all__"), f"{module} has no __all__"
    exported = set(mod.__all__) - {"__version__"}
    source = inspect.getsource(mod)
    for name in dir(mod):
        if name.startswith("_") or name in exported:
            continue
        obj = getattr(mod, name)
        if isinstance(obj, types.ModuleType):
            continue
        # data has no __module__: it is this module's when this module assigns it at top level
        defined_here = (getattr(obj, "__module__", None) == module if hasattr(obj, "__module__")
                        and not _is_data(obj) else re.search(rf"^{name}\s*[:=]", source, re.M) is not None)
        assert not defined_here, f"{module}.{name} is defined there and public but is not in __all__"
    documented_ids = {id(obj) for _, obj in _api_objects()}
    missing = sorted(n for n in exported if id(getattr(mod, n)) not in documented_ids)
    assert not missing, f"public but not in the API reference: {module}.{missing}"
    listed = set(documented().get(module, []))
    assert listed <= exported, f"documented but not public: {sorted(listed - exported)}"


def _members(cls: type) -> list[tuple[str, Any, Any]]:
    """(name, the value as looked up, the raw attribute) of the public members a class defines in quatdyn."""
    out = []
    for name in dir(cls):
        if name.startswith("_"):
            continue
        owner = next((k for k in cls.__mro__ if name in vars(k)), None)
        if owner is None or not owner.__module__.startswith("quatdyn"):
            continue
        out.append((name, getattr(cls, name), vars(owner)[name]))
    return out


def _is_data(raw: Any) -> bool:
    return raw is None or isinstance(raw, (int, float, str, tuple, frozenset, dict))




def test_every_documented_member_has_a_docstring() -> None:
    """autodoc leaves out members without a docstring: every public function, class, method and property
    must have one of its own to be in the reference."""
    from sphinx.pycode import ModuleAnalyzer

    bare = []
    for qual, obj in _api_objects():
        if not (inspect.isclass(obj) or callable(obj)):
            module, name = qual.rsplit(".", 1)
            if ("", name) not in ModuleAnalyzer.for_module(module).find_attr_docs():
                bare.append(f"{qual} (a constant needs a #: comment)")
            continue
        if not inspect.getdoc(obj):
            bare.append(qual)
        if inspect.isclass(obj):
            for name, value, raw in _members(obj):
                if _is_data(raw):
                    continue
                doc = getattr(raw, "__doc__", None) or getattr(value, "__doc__", None)
                if type(raw).__name__ == "member_descriptor":  # a slot: its doc is the __slots__ dict's value
                    slots = next(vars(k)["__slots__"] for k in obj.__mro__ if name in vars(k))
                    doc = slots.get(name) if isinstance(slots, dict) else None
                if not doc or doc == type(value).__doc__:
                    bare.append(f"{qual}.{name}")
    assert not bare, f"{len(bare)} public names without a docstring: {bare}"


def test_every_public_callable_has_an_example() -> None:
    """Every public module, function, class and method shows at least one example (`>>>`), and make test
    runs them (pytest --doctest-modules). Properties and constants are described, not exemplified: the class's
    example shows them."""
    bare = [m for m in public_modules() if ">>>" not in (importlib.import_module(m).__doc__ or "")]
    for qual, obj in _api_objects():
        if not (inspect.isclass(obj) or callable(obj)):
            continue
        if ">>>" not in (inspect.getdoc(obj) or ""):
            bare.append(qual)
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            for name, value, raw in _members(obj):
                if _is_data(raw) or isinstance(raw, property) or not callable(value):
                    continue
                if type(raw).__name__ in ("getset_descriptor", "member_descriptor"):
                    continue
                if ">>>" not in (inspect.getdoc(value) or ""):
                    bare.append(f"{qual}.{name}")
    assert not bare, f"{len(bare)} public callables without an example: {bare}"


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> pathlib.Path:
    built = os.environ.get("QUATDYN_DOCS_HTML")
    if built:
        path = pathlib.Path(built)
        if not path.is_absolute():
            path = ROOT / path
        assert (path / "index.html").is_file(), f"QUATDYN_DOCS_HTML={built} holds no built site (make docs)"
        return path
    out = tmp_path_factory.mktemp("docs") / "html"
    subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html", str(DOCS), str(out)],
                   check=True, cwd=ROOT)
    return out


def test_site_has_every_page(site: pathlib.Path) -> None:
    for page in ["index", "getting-started", "user-guide", "conventions", "seed-errata", "notebooks",
                 "api/index", "auto_examples/index", "rust"]:
        assert (site / f"{page}.html").is_file(), page
    for module, names in documented().items():
        mod = importlib.import_module(module)
        for name in names:
            page = site / "api" / "generated" / f"{module}.{name}.html"
            assert page.is_file(), f"{module}.{name}"
            obj = getattr(mod, name)
            # an alias (flight.FlightResult = reentry.EntryResult) is a pointer to the class's own page
            if inspect.isclass(obj) and not issubclass(obj, BaseException) and obj.__name__ == name:
                html = page.read_text()
                missing = [m for m, _, raw in _members(obj) if not _is_data(raw)
                           and f'id="{module}.{name}.{m}"' not in html]
                assert not missing, f"{module}.{name}'s page leaves out {missing}"
    examples = sorted((ROOT / "examples" / "gallery").glob("plot_*.py"))
    assert len(examples) >= 8
    for ex in examples:
        page = (site / "auto_examples" / f"{ex.stem}.html").read_text()
        assert re.search(r'<img [^>]*src="../_images/sphx_glr_' + ex.stem, page), f"{ex.stem} drew no figure"
    for nb in (ROOT / "examples" / "notebooks").glob("*.ipynb"):
        page = (site / "notebooks" / f"{nb.stem}.html").read_text()
        assert "cell_output" in page, f"the notebook {nb.stem} was not executed in the build"
    if os.environ.get("QUATDYN_DOCS_HTML"):  # make docs adds cargo doc; a bare sphinx build does not
        for crate in ["quatdyn_rot", "quatdyn_dyn", "quatdyn_frames", "quatdyn_est", "quatdyn_sim"]:
            assert (site / "rust" / crate / "index.html").is_file(), crate


def test_site_in_headless_chromium(site: pathlib.Path) -> None:
    """The front page and the re-entry gallery page (with its inline plotly figure) open with no page error
    and no request outside file:, and are saved as screenshots under out/docs-test/."""
    from test_views import CHROMIUM_ARGS, CHROMIUM, _browser_or_skip

    sync_playwright = _browser_or_skip()
    OUT.mkdir(parents=True, exist_ok=True)
    pages = {"front.png": site / "index.html", "gallery-reentry.png": site / "auto_examples" / "plot_reentry_cases.html"}
    with sync_playwright() as pw:  # type: ignore[operator]
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        try:
            for shot, path in pages.items():
                requests: list[str] = []
                errors: list[str] = []
                page = browser.new_page(viewport={"width": 1280, "height": 900})
                page.on("request", lambda req: requests.append(req.url))
                page.on("pageerror", lambda e: errors.append(str(e)))
                page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
                page.goto(path.as_uri(), wait_until="load")
                if "gallery" in shot:
                    page.wait_for_selector(".plotly-graph-div .main-svg", timeout=30_000)
                    plots = page.evaluate("document.querySelectorAll('.plotly-graph-div').length")
                    assert plots == 1, plots
                    page.locator(".plotly-graph-div").scroll_into_view_if_needed()
                page.screenshot(path=str(OUT / shot), full_page=False)
                page.close()
                outside = [u for u in requests if not u.startswith(("file://", "data:", "blob:", "about:"))]
                assert not outside, f"{path.name} asked the network for {outside}"
                assert not errors, f"{path.name}: {errors}"
        finally:
            browser.close()
    for shot in pages:
        assert (OUT / shot).stat().st_size > 10_000
