"""Finite rotation groups for ``Rotation.create_group``: cyclic Cn, dihedral Dn, and the tetrahedral (12),
octahedral (24) and icosahedral (60) groups, as quaternions (x, y, z, w).

T, O and I are the binary polyhedral groups modulo ±1 (Conway & Smith 2003, *On Quaternions and Octonions*,
§3.5): T from the 24 Hurwitz units, O adds ½√2(±1, ±1, 0, 0) and permutations, I adds the even permutations of
½(0, ±1, ±1/φ, ±φ).
"""

from __future__ import annotations

import itertools

import numpy as np

from quatdyn._core.arrays import F64
from quatdyn.errors import InputError

_PHI = (1.0 + np.sqrt(5.0)) / 2.0


def _even_permutations() -> list[tuple[int, ...]]:
    out = []
    for p in itertools.permutations(range(4)):
        inversions = sum(1 for i in range(4) for j in range(i + 1, 4) if p[i] > p[j])
        if inversions % 2 == 0:
            out.append(p)
    return out


def _unique_mod_sign(wxyz: list[tuple[float, ...]]) -> F64:
    """Rows (w, x, y, z) → unique rotations as (x, y, z, w), one per ±q pair, first non-zero entry positive."""
    seen: dict[tuple[float, ...], F64] = {}
    for q in wxyz:
        a = np.array(q, dtype=np.float64)
        nz = a[np.abs(a) > 1e-12]
        if nz[0] < 0:
            a = -a
        key = tuple(np.round(a, 9))
        seen.setdefault(key, a)
    arr = np.array(list(seen.values()))
    return np.ascontiguousarray(arr[:, [1, 2, 3, 0]])


def _tetrahedral() -> list[tuple[float, ...]]:
    units = [tuple(float(i == k) for i in range(4)) for k in range(4)]
    halves = [tuple(0.5 * s for s in signs) for signs in itertools.product((1.0, -1.0), repeat=4)]
    return units + halves


def create_group(group: object, axis: str = "Z") -> F64:
    if not isinstance(group, str):
        raise InputError("`group` argument must be a string")
    permitted = ["x", "y", "z", "X", "Y", "Z"]
    if axis not in permitted:
        raise InputError("`axis` must be one of " + ", ".join(permitted))
    if group in ("I", "O", "T"):
        rows = _tetrahedral()
        if group == "O":
            r = np.sqrt(0.5)
            for i, j in itertools.combinations(range(4), 2):
                for si, sj in itertools.product((1.0, -1.0), repeat=2):
                    row = [0.0] * 4
                    row[i], row[j] = si * r, sj * r
                    rows.append(tuple(row))
        elif group == "I":
            base = (0.0, 0.5, 0.5 / _PHI, 0.5 * _PHI)
            for p in _even_permutations():
                for signs in itertools.product((1.0, -1.0), repeat=3):
                    v = [base[0], base[1] * signs[0], base[2] * signs[1], base[3] * signs[2]]
                    rows.append(tuple(v[p[k]] for k in range(4)))
        return _unique_mod_sign(rows)
    if group[:1] in ("C", "D") and group[1:].isdigit() and int(group[1:]) < 1:
        raise InputError("Group order must be positive")
    if group[:1] in ("C", "D") and group[1:].isdigit() and int(group[1:]) >= 1:
        n = int(group[1:])
        ax = "xyz".index(axis.lower())
        half = np.pi * np.arange(n) / n  # half of the rotation angles 2πk/n
        q = np.zeros((n, 4))
        q[:, ax] = np.sin(half)
        q[:, 3] = np.cos(half)
        if group[0] == "C":
            return np.ascontiguousarray(q)
        # half turns about n axes perpendicular to `ax`, spaced by π/n, starting from the next basis axis
        a1, a2 = (ax + 1) % 3, (ax + 2) % 3
        d = np.zeros((n, 4))
        d[:, a1] = np.cos(half)
        d[:, a2] = np.sin(half)
        return np.ascontiguousarray(np.concatenate([q, d]))
    raise InputError("`group` must be one of 'I', 'O', 'T', 'Dn', 'Cn'")
