#!/usr/bin/env python3
"""The constants of the branch-free atan2 in crates/quatdyn-rot/src/branchless.rs.

atan(u) = u + u·v·R(v), v = u², on |u| ≤ 1.001·7/16 (the widest reduced argument). R is interpolated at the
n + 1 Chebyshev nodes of [0, V] in 60-digit arithmetic (mpmath) and written as monomial coefficients c₀…cₙ of v.
Also the two-part constants C = h, π/2 − h, π − h, π/2 + h for the reduction heads h = 0, atan(½), π/4.
Prints them with the bound max |v·(R̃ − R)| (the relative error the truncation adds to atan), also in units of
2⁻⁵³. python/tests/test_simd_kernels.py checks the committed constants against this script.
Run: .venv/bin/python tools/fit_atan_poly.py
"""

import mpmath as mp

mp.mp.dps = 60
DEGREE = 12
V = (mp.mpf(7) / 16 * (1 + mp.mpf("1e-3"))) ** 2


def r(v):
    if v == 0:
        return mp.mpf(-1) / 3
    s = mp.sqrt(v)
    return (mp.atan(s) / s - 1) / v


def coefficients() -> list[float]:
    """c₀…cₙ of R̃ rounded to doubles."""
    n = DEGREE
    nodes = [V / 2 * (1 + mp.cos(mp.pi * (k + mp.mpf(1) / 2) / (n + 1))) for k in range(n + 1)]
    a = mp.matrix([[x**j for j in range(n + 1)] for x in nodes])
    c = mp.lu_solve(a, mp.matrix([r(x) for x in nodes]))
    return [float(c[j]) for j in range(n + 1)]


def constants() -> list[tuple[str, list[float], list[float]]]:
    """(case, head, remainder) of C = h, π/2 − h, π − h, π/2 + h for h = 0, atan(½), π/4."""
    heads = [mp.mpf(0), mp.atan(mp.mpf(1) / 2), mp.pi / 4]
    out = []
    for name, c in [("h", lambda h: h), ("π/2 − h", lambda h: mp.pi / 2 - h), ("π − h", lambda h: mp.pi - h),
                    ("π/2 + h", lambda h: mp.pi / 2 + h)]:
        vals = [c(h) for h in heads]
        hi = [float(x) for x in vals]
        out.append((name, hi, [float(x - mp.mpf(h)) for x, h in zip(vals, hi)]))
    return out


def main() -> None:
    n = DEGREE
    cf = coefficients()
    err = max(abs(sum(mp.mpf(cf[j]) * x**j for j in range(n + 1)) - r(x)) * x for x in [V * i / 2000 for i in range(2001)])
    print(f"// max |v·(R̃ − R)| = {mp.nstr(err, 3)} = {mp.nstr(err / mp.mpf(2) ** -53, 3)} · 2⁻⁵³ on [0, {float(V)!r}]")
    print(f"const ATAN_R: [f64; {n + 1}] = [")
    for x in cf:
        print(f"    {x!r},")
    print("];")
    for name, hi, lo in constants():
        print(f"// {name} for h = 0, atan(1/2), π/4: {hi!r} {lo!r}")

if __name__ == "__main__":
    main()
