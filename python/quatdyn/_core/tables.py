"""Results as pandas DataFrames: one column per component, units per column in ``.attrs['units']`` (the form
``MonteCarloResult.runs`` and ``EntryResult.to_pandas`` use). Arrays of shape (N, k) become columns
``name_<label>`` (labels given, else 0…k−1), (N, a, b) become ``name_<i>_<j>``; values are copied exactly."""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from quatdyn._core.extras import needs

WXYZ = ("w", "x", "y", "z")
XYZ = ("x", "y", "z")

#: one block of a frame: (name, array with N rows, unit — one for the block, or one per component (a list for
#: (N, k), a list of lists for (N, a, b)) — and the component labels or None)
Block = tuple[str, Any, Any, Sequence[str] | None]


def frame(blocks: Sequence[Block], what: str, **attrs: Any) -> Any:
    """A DataFrame of the blocks (None arrays left out), units in ``.attrs['units']``, ``attrs`` added."""
    with needs("pandas", what):
        import pandas as pd  # type: ignore[import-untyped]
    columns: dict[str, np.ndarray] = {}
    units: dict[str, str] = {}
    for name, array, unit, labels in blocks:
        if array is None:
            continue
        a = np.asarray(array, dtype=np.float64)
        if a.ndim == 1:
            cells = {name: (a, unit)}
        elif a.ndim == 2:
            tags = list(labels) if labels is not None else [str(i) for i in range(a.shape[1])]
            cells = {f"{name}_{tag}": (a[:, k], unit if isinstance(unit, str) else unit[k]) for k, tag in enumerate(tags)}
        else:
            cells = {f"{name}_{i}_{j}": (a[:, i, j], unit if isinstance(unit, str) else unit[i][j])
                     for i in range(a.shape[1]) for j in range(a.shape[2])}
        for col, (values, u) in cells.items():
            columns[col] = np.array(values, copy=True)
            units[col] = u
    df = pd.DataFrame(columns)
    df.attrs.update(units=units, **attrs)
    return df


def product_units(units: Sequence[str]) -> list[list[str]]:
    """The unit of each covariance element P_ij = E[δx_i δx_j] from the states' units ("rad", "rad/s", "1")."""

    def times(a: str, b: str) -> str:
        if a == "1":
            return b
        if b == "1":
            return a
        num = [u.split("/")[0] for u in (a, b)]
        den = [u.split("/")[1] for u in (a, b) if "/" in u]
        top = f"{num[0]}²" if num[0] == num[1] else f"{num[0]}·{num[1]}"
        if not den:
            return top
        return f"{top}/{den[0]}²" if len(den) == 2 and den[0] == den[1] else f"{top}/{'·'.join(den)}"

    return [[times(a, b) for b in units] for a in units]


def html_num(v: float) -> str:
    """A value for an HTML table: 6 significant digits, NaN as a dash."""
    return "–" if v != v else f"{v:.6g}"


def html_table(title: str, rows: Sequence[tuple[str, Any, str]], header: Sequence[str] = ("", "value", "unit")) -> str:
    """Jupyter's view of a result: a bold title and a (name, value, unit) table; names and units are escaped,
    numbers get :func:`html_num`, vectors are shown component by component."""
    import html

    def cell(v: Any) -> str:
        if isinstance(v, str):
            return html.escape(v)
        a = np.asarray(v, dtype=np.float64)
        return html_num(float(a)) if a.ndim == 0 else "(" + ", ".join(html_num(float(x)) for x in a.ravel()) + ")"

    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = "".join(f"<tr><th style='text-align:left'>{html.escape(n)}</th><td>{cell(v)}</td>"
                   f"<td>{html.escape(u)}</td></tr>" for n, v, u in rows)
    return f"<div>{title}<table><tr>{head}</tr>{body}</table></div>"
