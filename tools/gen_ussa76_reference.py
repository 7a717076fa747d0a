#!/usr/bin/env python3
"""An independent evaluation of the U.S. Standard Atmosphere 1976 above 86 km, from the standard's defining
equations, for checking the shipped table between the altitudes Table I prints.

The shipped table (crates/quatdyn-sim/src/ussa76_upper.rs) comes from the ussa1976 package corrected to Table I;
this script shares no code or data with it. It integrates the standard's number-density equations itself
(NOAA-S/T 76-1562, Part 1, "the upper atmosphere"):

  * kinetic temperature: isothermal 186.8673 K to 91 km, the ellipse T_c + A [1 - ((Z - 91)/a)^2]^(1/2) to
    110 km, +12 K/km to 120 km, then T_inf - (T_inf - T_10) exp(-lambda xi), xi = (Z - 120)(r0 + 120)/(r0 + Z);
  * N2: hydrostatic with the sea-level mean molecular weight M0 below 100 km (mixed) and M_N2 above;
  * O, O2, Ar, He: molecular diffusion D_i = a_i (T/273.15)^b_i / N (N = n(N2) for O and O2, n(N2) + n(O) +
    n(O2) for Ar and He) against eddy diffusion K (120 m^2/s to 95 km, K7 exp[1 - 400/(400 - (Z - 95)^2)] to
    115 km, 0 above), thermal diffusion alpha_i, the mixture weight M (M0 below 100 km, the weight of the gases
    in N above) in the eddy term, and the vertical-flux terms Q_i (Z - U_i)^2 exp[-W_i (Z - U_i)^3] (and for O
    below 97 km q (97 - Z)^2 exp[-w (97 - Z)^3]):
      d ln n_i/dZ = -(1/T) dT/dZ - g/(R* T) D_i/(D_i + K) [M_i + M K/D_i + alpha_i (R*/g) dT/dZ] - flux_i;
  * H from 150 km: n_H = (T_500/T)^(1+alpha) e^(-tau) [n_H(500) + phi int_Z^500 (T/T_500)^(1+alpha) e^tau / D_H dZ],
    tau(Z) = int_500^Z g M_H/(R* T) dZ, phi = 7.2e11 m^-2 s^-1, D_H against N2 + O + O2 + Ar + He, the flux term
    applied only below 500 km;
  * p = sum(n) k T, rho = sum(n M)/N_A, with the standard's constants (k = 1.380622e-23 J/K,
    N_A = 6.022169e26 /kmol, R* = 8314.32 J/(kmol K), g = g0 (r0/(r0 + Z))^2, r0 = 6356.766 km).

The ODEs are integrated by scipy's DOP853 at rtol 1e-12 in pieces between the breakpoints of the profiles, so
the only approximation is the standard's own. Run: make reference (numpy, scipy). Output:
crates/quatdyn-sim/tests/data/ussa76_equations.json — Table I's 16 printed altitudes (to show this evaluation
reproduces the standard's own numbers) and a grid between them.
"""

from __future__ import annotations

import pathlib

import numpy as np
import scipy
from scipy.integrate import quad, solve_ivp
from ussa76_table_i import TABLE_I

from _provenance import provenance, write

OUT = pathlib.Path(__file__).resolve().parent.parent / "crates/quatdyn-sim/tests/data/ussa76_equations.json"

K_BOLTZMANN = 1.380622e-23
N_A = 6.022169e26
R_STAR = 8314.32
G0 = 9.80665
R0_KM = 6356.766
M0 = 28.9644
GASES = ("N2", "O", "O2", "Ar", "He")
M = {"N2": 28.0134, "O": 15.9994, "O2": 31.9988, "Ar": 39.948, "He": 4.0026, "H": 1.00797}
N86 = {"N2": 1.129794e20, "O": 8.6e16, "O2": 3.030898e19, "Ar": 1.3514e18, "He": 7.5817e14}
N_H500 = 8.0e10
PHI_H = 7.2e11
ALPHA = {"N2": 0.0, "O": 0.0, "O2": 0.0, "Ar": 0.0, "He": -0.40, "H": -0.25}
DIFF_A = {"O": 6.986e20, "O2": 4.863e20, "Ar": 4.487e20, "He": 1.700e21, "H": 3.305e21}  # 1/(m s)
DIFF_B = {"O": 0.750, "O2": 0.750, "Ar": 0.870, "He": 0.691, "H": 0.500}
# vertical-flux constants in km: Q (km^-3), U (km), W (km^-3); O has a second term below 97 km
FLUX = {"O": (-5.809644e-4, 56.90311, 2.706240e-5), "O2": (1.366212e-4, 86.0, 8.333333e-5),
        "Ar": (9.434079e-5, 86.0, 8.333333e-5), "He": (-2.457369e-4, 86.0, 6.666667e-4)}
FLUX_O_LOW = (-3.416248e-3, 97.0, 5.008765e-4)
# gases each one diffuses through (the N of D_i and the M of its eddy term)
PARTNERS = {"O": ("N2",), "O2": ("N2",), "Ar": ("N2", "O", "O2"), "He": ("N2", "O", "O2"),
            "H": ("N2", "O", "O2", "Ar", "He")}
BREAKS_KM = [86.0, 91.0, 95.0, 97.0, 100.0, 110.0, 115.0, 120.0, 150.0, 500.0, 1000.0]



def temperature(z):
    """Kinetic temperature (K) and dT/dZ (K/km) at geometric altitude z (km)."""
    if z < 91.0:
        return 186.8673, 0.0
    if z < 110.0:
        u = (z - 91.0) / -19.9429
        s = np.sqrt(1.0 - u * u)
        return 263.1905 - 76.3232 * s, -76.3232 * u / (19.9429 * s)
    if z < 120.0:
        return 240.0 + 12.0 * (z - 110.0), 12.0
    lam = 12.0 / (1000.0 - 360.0)
    b = (R0_KM + 120.0) / (R0_KM + z)
    e = 640.0 * np.exp(-lam * (z - 120.0) * b)
    return 1000.0 - e, lam * b * b * e


def gravity(z):
    return G0 * (R0_KM / (R0_KM + z)) ** 2


def eddy(z):
    if z < 95.0:
        return 120.0
    if z < 115.0:
        return 120.0 * np.exp(1.0 - 400.0 / (400.0 - (z - 95.0) ** 2))
    return 0.0


def flux(gas, z):
    q, u, w = FLUX[gas]
    x = q * (z - u) ** 2 * np.exp(-w * (z - u) ** 3)
    if gas == "O" and z < 97.0:
        q, u, w = FLUX_O_LOW
        x += q * (u - z) ** 2 * np.exp(-w * (u - z) ** 3)
    return x


def diffusion(gas, t, n):
    """Molecular diffusion coefficient (m^2/s) of `gas` and the mean weight of the gases it diffuses through."""
    part = PARTNERS[gas]
    total = sum(n[p] for p in part)
    weight = sum(n[p] * M[p] for p in part) / total
    return DIFF_A[gas] * (t / 273.15) ** DIFF_B[gas] / total, weight


def rhs(z, y):
    n = dict(zip(GASES, np.exp(y)))
    t, dt = temperature(z)
    g = gravity(z)
    k = eddy(z)
    mixed = z < 100.0
    out = np.empty(5)
    # per km: the factor 1e3 turns g M/(R* T) from 1/m into 1/km
    out[0] = -dt / t - 1e3 * g * (M0 if mixed else M["N2"]) / (R_STAR * t)
    for i, gas in enumerate(GASES[1:], start=1):
        d, weight = diffusion(gas, t, n)
        m_mix = M0 if mixed else weight
        thermal = ALPHA[gas] * R_STAR / g * dt / 1e3
        f = 1e3 * g / (R_STAR * t) * d / (d + k) * (M[gas] + m_mix * k / d + thermal)
        out[i] = -dt / t - f - flux(gas, z)
    return out


def major_gases():
    """ln number densities of N2, O, O2, Ar, He as a callable of altitude (km, 86-1000): the pieces' dense
    outputs, integrated between the breakpoints where a profile changes form."""
    y = np.log([N86[g] for g in GASES])
    pieces = []
    for a, b in zip(BREAKS_KM[:-1], BREAKS_KM[1:]):
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)
        pieces.append((a, b, sol.sol))
        y = sol.y[:, -1]

    def ln_n(z):
        for a, b, f in pieces:
            if a <= z <= b:
                return f(z)
        raise ValueError(f"{z} km is outside 86-1000 km")

    return ln_n


def hydrogen(ln_n, z):
    """Atomic hydrogen number density (1/m^3) at z (km); zero below 150 km."""
    if z < 150.0:
        return 0.0
    t500 = temperature(500.0)[0]
    gmr = lambda s: 1e3 * gravity(s) * M["H"] / (R_STAR * temperature(s)[0])
    tau = lambda s: quad(gmr, 500.0, s, epsabs=0.0, epsrel=1e-13, limit=200)[0]

    def integrand(s):
        t = temperature(s)[0]
        d, _ = diffusion("H", t, dict(zip(GASES, np.exp(ln_n(s)))))
        return 1e3 * (t / t500) ** (1.0 + ALPHA["H"]) * np.exp(tau(s)) / d

    flux_part = PHI_H * quad(integrand, z, 500.0, epsabs=0.0, epsrel=1e-11, limit=200)[0] if z < 500.0 else 0.0
    t = temperature(z)[0]
    return (t500 / t) ** (1.0 + ALPHA["H"]) * np.exp(-tau(z)) * (N_H500 + flux_part)


def state(ln_n, z):
    """Kinetic temperature (K), pressure (Pa), density (kg/m^3) and the number densities at z (km)."""
    n = dict(zip(GASES, np.exp(ln_n(z))))
    n["H"] = hydrogen(ln_n, z)
    t = temperature(z)[0]
    p = sum(n.values()) * K_BOLTZMANN * t
    rho = sum(n[g] * M[g] for g in n) / N_A
    return t, p, rho, n


def grid_km():
    """Altitudes between Table I's printed ones, denser where the profiles bend."""
    printed = {r[0] for r in TABLE_I}
    z = np.unique(np.concatenate([np.arange(86.5, 130.0, 0.5), np.arange(131.0, 300.0, 3.0),
                                  np.arange(307.0, 1000.0, 10.0)]))
    return [float(v) for v in z if round(float(v), 6) not in printed]


def main():
    ln_n = major_gases()
    table = []
    worst_p = worst_r = 0.0
    for zk, p_i, r_i in TABLE_I:
        t, p, rho, n = state(ln_n, float(zk))
        table.append({"z": zk * 1e3, "t": t, "p": p, "rho": rho, "n": n,
                      "table_i_p": p_i, "table_i_rho": r_i})
        worst_p, worst_r = max(worst_p, abs(p / p_i - 1)), max(worst_r, abs(rho / r_i - 1))
        print(f"{zk:5.0f} km  p {p:.5e} vs {p_i:.4e} ({p / p_i - 1:+.1e})  rho {rho:.4e} vs {r_i:.3e} "
              f"({rho / r_i - 1:+.1e})")
    print(f"worst relative difference from Table I: p {worst_p:.1e}, rho {worst_r:.1e}")
    between = []
    for zk in grid_km():
        t, p, rho, _ = state(ln_n, zk)
        between.append({"z": zk * 1e3, "t": t, "p": p, "rho": rho})
    data = {
        "provenance": provenance(__file__, {"scipy": scipy.__version__},
                                 "the U.S. Standard Atmosphere 1976 upper-atmosphere equations integrated "
                                 "independently (scipy DOP853, rtol 1e-12)"),
        "table_i_check": {"worst_rel_p": worst_p, "worst_rel_rho": worst_r},
        "table_i": table,
        "between": between,
    }
    write(OUT, data)
    print(f"wrote {OUT.name}: {len(table)} printed altitudes, {len(between)} between")


if __name__ == "__main__":
    main()
