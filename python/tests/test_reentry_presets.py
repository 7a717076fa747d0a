"""The preset figures README.md and docs/reentry.md print, asserted.

Masses, CG stations and offsets and the zero-α axial force (hence m/(C_A S)) are computed here by hand from the
documented geometry — shell areas, centroids and the Newtonian pressure integral written out in closed form or
as scipy quadratures, sharing nothing with the Rust mass and aerodynamics code. The static margins, trim angles
and the default run's peak decelerations have no closed form here: they are regression values, the figures
docs/reentry.md prints (from `make demo`, issue 7's closing note), asserted to the digits printed."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from quatdyn import reentry as rt

# docs/reentry.md "Presets": 8°, r_b = 0.25 m, r_n = 25 mm; carbon phenolic 1450 kg/m³, 30 mm at the nose to
# 6 mm at the base, linear along the slant; 4 mm aluminium base (2700 kg/m³); window 1900 kg/m³ × 20 mm over
# slant 1.05–1.35 m from the virtual apex and azimuth −30°…30° about +x_b from +y_b; warhead 120 kg, CG 0.80 m aft
TH, RB, RN = math.radians(8.0), 0.25, 0.025
SIG_N, SIG_B = 1450.0 * 0.030, 1450.0 * 0.006
SIG_BASE, SIG_WIN = 2700.0 * 0.004, 1900.0 * 0.020
WIN_S, WIN_PHI = (1.05, 1.35), math.radians(30.0)
WARHEAD = (120.0, 0.80)


def hand_mass_properties(case: str) -> tuple[float, float, float]:
    """(mass kg, CG station m aft of the nose tip, CG distance from the axis m) by hand."""
    s, c = math.sin(TH), math.cos(TH)
    # nose cap: a spherical zone of the sphere centred r_n aft of the tip, from the tip to the tangency
    # (polar angle π/2 − θ_c); its area is 2π r_n h and (Archimedes) its centroid sits mid-height
    h_cap = RN * (1.0 - s)
    parts = [(SIG_N * 2 * math.pi * RN * h_cap, RN - (RN * s + RN) / 2.0, 0.0)]
    # cone: slant s' from the virtual apex, radius s' sin θ_c, area element s' sin θ_c ds' dφ
    rho_t, x_t = RN * c, RN * (1.0 - s)  # tangency radius and station
    s_t, s_b = rho_t / s, RB / s
    apex = x_t - s_t * c  # station of the virtual apex (ahead of the tip: negative)
    sigma = lambda u: SIG_N + (SIG_B - SIG_N) * (u - s_t) / (s_b - s_t)
    m_cone = 2 * math.pi * s * quad(lambda u: sigma(u) * u, s_t, s_b, epsrel=1e-14)[0]
    x_cone = 2 * math.pi * s * quad(lambda u: sigma(u) * u * (apex + u * c), s_t, s_b, epsrel=1e-14)[0] / m_cone
    parts.append((m_cone, x_cone, 0.0))
    parts.append((SIG_BASE * math.pi * RB**2, apex + s_b * c, 0.0))
    if case in ("window", "warhead"):
        # the window replaces the shell over its patch: add (σ_w − σ) there; lateral moment ∫ρ cos φ dφ = 2ρ sin 30°
        dm = lambda u: (SIG_WIN - sigma(u)) * u * s
        m_w = 2 * WIN_PHI * quad(dm, *WIN_S, epsrel=1e-14)[0]
        x_w = 2 * WIN_PHI * quad(lambda u: dm(u) * (apex + u * c), *WIN_S, epsrel=1e-14)[0] / m_w
        y_w = 2 * math.sin(WIN_PHI) * quad(lambda u: dm(u) * u * s, *WIN_S, epsrel=1e-14)[0] / m_w
        parts.append((m_w, x_w, y_w))
    if case == "warhead":
        parts.append((WARHEAD[0], WARHEAD[1], 0.0))
    m = sum(p[0] for p in parts)
    return m, sum(p[0] * p[1] for p in parts) / m, abs(sum(p[0] * p[2] for p in parts) / m)


def hand_axial_force_coefficient(mach: float) -> float:
    """Modified-Newtonian C_A at α = 0 of the preset sphere-cone: C_p,max [r_n²(1 − sin⁴θ_c)/2 +
    sin²θ_c (r_b² − r_n² cos²θ_c)]/r_b² (cap: ∫cos³η sin η dη; cone: sin²θ_c times its projected area; base
    shadowed), C_p,max from Rayleigh's pitot formula (NACA 1135 eq. 100, γ = 1.4)."""
    g = 1.4
    m2 = mach * mach
    p02_p1 = ((g + 1) ** 2 * m2 / (4 * g * m2 - 2 * (g - 1))) ** (g / (g - 1)) * (1 - g + 2 * g * m2) / (g + 1)
    cp_max = 2.0 / (g * m2) * (p02_p1 - 1.0)
    s = math.sin(TH)
    return cp_max * (RN**2 * (1 - s**4) / 2 + s**2 * (RB**2 - RN**2 * math.cos(TH) ** 2)) / RB**2


# docs/reentry.md "Presets" table: (mass kg, CG station m, CG offset mm, static margin, m/(C_A S) kg/m², trim °)
DOCS = {
    "empty": (32.09, 0.919, 0.0, 0.284, 3680.0, 0.0),
    "window": (32.96, 0.922, 4.27, 0.277, 3780.0, 0.044),
    "warhead": (152.96, 0.826, 0.92, 0.468, 17550.0, 0.0056),
}


@pytest.mark.parametrize("case", rt.PRESETS)
def test_preset_mass_properties_match_a_hand_computation(case: str) -> None:
    v = rt.vehicle(case, mach=14.0)
    m, station, offset = hand_mass_properties(case)
    print(f"{case}: mass {v.mass:.9f} vs {m:.9f} kg, CG {v.cg_station:.9f} vs {station:.9f} m, "
          f"off axis {v.cg_offset * 1e3:.6f} vs {offset * 1e3:.6f} mm")
    # both are exact up to rounding (closed forms vs quadrature at 1e-14); measured 4.4e-16 relative in mass and
    # 1.1e-16 m in the CG
    assert v.mass == pytest.approx(m, rel=1e-14)
    assert v.cg_station == pytest.approx(station, abs=1e-12)
    assert v.cg_offset == pytest.approx(offset, abs=1e-12)
    # the window sits at +y_b (azimuth 0 is +y_b), so the CG moves toward it
    assert case == "empty" or v.cg_b[1] > 0
    c_a = hand_axial_force_coefficient(14.0)
    # measured 8.2e-13 (the Rust side integrates the surface by Gauss–Legendre rules)
    assert v.derivatives["c_a0"] == pytest.approx(c_a, rel=1e-11)
    assert v.derivatives["ballistic_coefficient"] == pytest.approx(m / (c_a * v.reference_area), rel=1e-11)
    # and the figures the docs print, to their printed digits
    d_m, d_st, d_off, *_ = DOCS[case]
    assert round(v.mass, 2) == d_m and round(v.cg_station, 3) == d_st and round(v.cg_offset * 1e3, 2) == d_off


# the default run's summary, docs/reentry.md "The default run": peak axial deceleration (g) and its altitude (km)
DEFAULT_RUN = {"empty": (64.1, 13.4), "window": (64.0, 13.3), "warhead": (52.6, 4.2)}


@pytest.mark.parametrize("case", rt.PRESETS)
def test_default_run_figures_as_printed(case: str) -> None:
    s = rt.run(case=case).summary
    _, _, _, margin, beta, trim = DOCS[case]
    print(f"{case}: static margin {s['static_margin']:.4f}, m/(C_A S) {s['ballistic_coefficient']:.1f} kg/m², "
          f"trim {s['trim_angle']:.5f}°, peak {s['peak_axial_load']:.3f} g at {s['peak_axial_load_altitude']:.1f} m")
    # regression values (the derivatives at each run's peak-q Mach number, M 14.3–14.7)
    assert round(s["static_margin"], 3) == margin
    assert round(s["ballistic_coefficient"], -1) == beta
    assert float(f"{s['trim_angle']:.2g}") == trim if trim else s["trim_angle"] < 1e-9
    n, h_km = DEFAULT_RUN[case]
    assert round(s["peak_axial_load"], 1) == n and round(s["peak_axial_load_altitude"] / 1e3, 1) == h_km
