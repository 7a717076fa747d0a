#!/usr/bin/env python3
"""Coefficients of the atan polynomial in crates/quatdyn-rot/src/lanes.rs (the vectorized atan2).

atan(u) = u + u·v·R(v), v = u², on |u| ≤ 7/16·1.001 (the widest reduced argument); R is interpolated at the n + 1 Chebyshev nodes of
[0, V] in 60-digit arithmetic (mpmath) and written as monomial coefficients c₀…cₙ of v (Horner order reversed).
Prints the Rust constant and the bound max |v·(R̃ − R)| (the relative error the truncation adds to atan), which
is in units of 2⁻⁵³ the second number. Run: .venv/bin/python tools/gen_atan_poly.py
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


def main() -> None:
    n = DEGREE
    nodes = [V / 2 * (1 + mp.cos(mp.pi * (k + mp.mpf(1) / 2) / (n + 1))) for k in range(n + 1)]
    a = mp.matrix([[x**j for j in range(n + 1)] for x in nodes])
    c = mp.lu_solve(a, mp.matrix([r(x) for x in nodes]))
    cf = [float(c[j]) for j in range(n + 1)]
    err = max(abs(sum(mp.mpf(cf[j]) * x**j for j in range(n + 1)) - r(x)) * x for x in [V * i / 2000 for i in range(2001)])
    print(f"// max |v·(R̃ − R)| = {mp.nstr(err, 3)} = {mp.nstr(err / mp.mpf(2) ** -53, 3)} · 2⁻⁵³ on [0, {float(V)!r}]")
    print(f"const ATAN_R: [f64; {n + 1}] = [")
    for x in cf:
        print(f"    {x!r},")
    print("];")
    heads = {"0": mp.mpf(0), "atan(1/2)": mp.atan(mp.mpf(1) / 2), "π/4": mp.pi / 4}
    for name, c in [("h", lambda h: h), ("π/2 − h", lambda h: mp.pi / 2 - h), ("π − h", lambda h: mp.pi - h),
                    ("π/2 + h", lambda h: mp.pi / 2 + h)]:
        vals = [c(h) for h in heads.values()]
        hi = [float(x) for x in vals]
        lo = [float(x - mp.mpf(h)) for x, h in zip(vals, hi)]
        print(f"// {name} for h = {', '.join(heads)}: {hi!r} {lo!r}")


if __name__ == "__main__":
    main()
