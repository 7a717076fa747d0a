#!/usr/bin/env python3
"""Generate the frames crate's reference data from independent libraries.

Oracles:
  * pymap3d 3.2 for WGS-84 geodetic <-> ECEF, ENU, NED and AER;
  * pyerfa 2.0 (the IAU SOFA algorithms) for leap seconds (dat), ERA (era00), GMST (gmst06), IAU 2006
    precession (pfw06, obl06), IAU 2000B nutation (nut00b), the equation of the equinoxes (ee00b), polar motion
    (pom00, sp00), the equinox-based GCRS->ITRS matrix built from those pieces (c2teqx) and the full IAU
    2006/2000A matrix (c2t06a).

Run:  make reference
Output: crates/quatdyn-frames/tests/data/reference.json
"""

from __future__ import annotations

import pathlib

import warnings

import erfa
import numpy as np
import pymap3d

from _provenance import provenance, write

OUT = pathlib.Path(__file__).resolve().parent.parent / "crates/quatdyn-frames/tests/data/reference.json"


def geodesy(rng):
    pts = [(90.0, 0.0, 0.0), (-90.0, 123.0, 500.0), (0.0, 0.0, 0.0), (0.0, 180.0, -1000.0), (0.0, -90.0, 1.0e7),
           (45.0, 45.0, -1000.0), (89.999999, 10.0, 100.0), (-0.000001, -179.9, 20.0), (37.0, -122.0, 10.0)]
    for _ in range(60):
        pts.append((rng.uniform(-90, 90), rng.uniform(-180, 180), rng.uniform(-1000, 1.0e7)))
    rows = []
    for lat, lon, h in pts:
        x, y, z = pymap3d.geodetic2ecef(lat, lon, h)
        rows.append({"lat": lat, "lon": lon, "h": h, "ecef": [x, y, z]})
    # pymap3d's inverse against the truth the point was made from: 30 points from 5 km below the ellipsoid to
    # 100 km (where it is good to 1e-11 deg), 10 up to 2000 km (it degrades to 6e-7 deg); its own error is kept
    # so the comparison can allow for it
    # (drawn from their own generator; the shared one advances as it did for the rows these replaced, so the later
    # sections keep the dates and sites the docs quote figures for)
    for _ in range(40):
        rng.normal(size=3), rng.uniform(6.0e6, 2.0e7)
    own = np.random.default_rng(20261215)
    inv = []
    for k in range(40):
        lat, lon = own.uniform(-90, 90), own.uniform(-180, 180)
        h = own.uniform(-5e3, 1e5) if k < 30 else own.uniform(1e5, 2e6)
        r = np.array(pymap3d.geodetic2ecef(lat, lon, h))
        plat, plon, ph = (float(v) for v in pymap3d.ecef2geodetic(*r))
        inv.append({"ecef": r.tolist(), "lat": plat, "lon": plon, "h": ph, "truth": [lat, lon, h],
                    "pymap3d_error": [abs(plat - lat), abs((plon - lon + 180) % 360 - 180), abs(ph - h)]})
    return rows, inv


def local(rng):
    rows = []
    for _ in range(30):
        lat0, lon0, h0 = rng.uniform(-89, 89), rng.uniform(-180, 180), rng.uniform(-100, 3000)
        lat, lon, h = lat0 + rng.uniform(-3, 3), lon0 + rng.uniform(-3, 3), rng.uniform(0, 4.0e5)
        x, y, z = pymap3d.geodetic2ecef(lat, lon, h)
        e, n, u = pymap3d.ecef2enu(x, y, z, lat0, lon0, h0)
        nn, ee, dd = pymap3d.ecef2ned(x, y, z, lat0, lon0, h0)
        az, el, sr = pymap3d.ecef2aer(x, y, z, lat0, lon0, h0)
        rows.append({"site": [lat0, lon0, h0], "ecef": [x, y, z], "enu": [e, n, u], "ned": [nn, ee, dd],
                     "aer": [az, el, sr]})
    return rows


def earth_orientation(rng):
    rows = []
    for _ in range(40):
        y = int(rng.integers(2000, 2031))
        mo, d = int(rng.integers(1, 13)), int(rng.integers(1, 29))
        hh, mi, ss = int(rng.integers(0, 24)), int(rng.integers(0, 60)), float(rng.uniform(0, 60))
        dut1 = float(rng.uniform(-0.9, 0.9))
        xp, yp = float(rng.uniform(-0.3, 0.3)), float(rng.uniform(-0.3, 0.6))  # arcsec
        u1, u2 = erfa.dtf2d("UTC", y, mo, d, hh, mi, ss)
        a1, a2 = erfa.utctai(u1, u2)
        t1, t2 = erfa.taitt(a1, a2)
        b1, b2 = erfa.utcut1(u1, u2, dut1)
        tt = ((t1 - 2451545.0) + t2) / 36525.0
        dpsi, deps = erfa.nut00b(t1, t2)
        gamb, phib, psib, epsa = erfa.pfw06(t1, t2)
        npb = erfa.fw2m(gamb, phib, psib + dpsi, epsa + deps)
        gst = erfa.gmst06(b1, b2, t1, t2) + erfa.ee00b(t1, t2)
        asec = np.pi / 648000.0
        rpom = erfa.pom00(xp * asec, yp * asec, erfa.sp00(t1, t2))
        rows.append({
            "utc": [y, mo, d, hh, mi, ss], "dut1": dut1, "xp_arcsec": xp, "yp_arcsec": yp,
            "dat": float(erfa.dat(y, mo, d, 0.0)), "tt": [t1, t2], "ut1": [b1, b2], "t": tt,
            "era": float(erfa.era00(b1, b2)), "gmst": float(erfa.gmst06(b1, b2, t1, t2)),
            "nut00b": [float(dpsi), float(deps)], "pfw06": [float(gamb), float(phib), float(psib), float(epsa)],
            "ee00b": float(erfa.ee00b(t1, t2)),
            "c2t_2000b_nopm": erfa.c2teqx(npb, gst, np.eye(3)).tolist(),
            "c2t_2000b_pm": erfa.c2teqx(npb, gst, rpom).tolist(),
            "c2t06a_nopm": erfa.c2t06a(t1, t2, b1, b2, 0.0, 0.0).tolist(),
            "c2t06a_pm": erfa.c2t06a(t1, t2, b1, b2, xp * asec, yp * asec).tolist(),
        })
    return rows


def main():
    warnings.simplefilter("ignore", erfa.ErfaWarning)  # "dubious year": dates after the bundled leap-second table
    rng = np.random.default_rng(20261212)
    fwd, inv = geodesy(rng)
    data = {
        "provenance": provenance(__file__, {"pymap3d": pymap3d.__version__, "pyerfa": erfa.__version__},
                                 "pymap3d geodetic and local-frame conversions; erfa (SOFA) time scales, Earth "
                                 "rotation angle, GMST/GAST and the IAU 2006/2000A GCRS-ITRS matrix"),
        "geodetic_to_ecef": fwd,
        "ecef_to_geodetic": inv,
        "local": local(rng),
        "earth_orientation": earth_orientation(rng),
    }
    write(OUT, data)
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
