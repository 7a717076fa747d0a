"""Copies the NASA NESC 6-DOF check-case reference data into the repository, trimmed to the compared columns.

Source: NASA Engineering and Safety Center, "Six degree-of-freedom (6-DOF) Flight Simulation Check-cases",
NASA/TM-2015-218675 (Murri, Jackson, Shelton et al., 2015): the published time histories of up to six
independent simulation tools (`atmos_NN_sim_MM.csv`, MM = the tool) for atmospheric cases 1, 2, 6 and 9.

    python tools/import_nesc.py SOURCE_DIR

SOURCE_DIR holds the report's `atmos_NN_<name>/atmos_NN_sim_MM.csv` folders. Written: `examples/nesc/reference/
atmos_NN/sim_MM.csv` (the report's units: ft, slug, deg, s) sampled at the 0.1 s grid all tools share, only the
columns quatdyn compares, with the first occurrence of a repeated column, and `provenance.json` (the source files'
SHA-256, the columns kept, the sampling).
"""

from __future__ import annotations

import csv
import hashlib
import json
import pathlib
import sys

from _provenance import provenance, write

COLUMNS = [
    "time",
    "gePosition_ft_X", "gePosition_ft_Y", "gePosition_ft_Z",
    "feVelocity_ft_s_X", "feVelocity_ft_s_Y", "feVelocity_ft_s_Z",
    "altitudeMsl_ft", "latitude_deg", "longitude_deg",
    "eulerAngle_deg_Yaw", "eulerAngle_deg_Pitch", "eulerAngle_deg_Roll",
    "bodyAngularRateWrtEi_deg_s_Roll", "bodyAngularRateWrtEi_deg_s_Pitch", "bodyAngularRateWrtEi_deg_s_Yaw",
    "airDensity_slug_ft3", "speedOfSound_ft_s", "mach", "dynamicPressure_lbf_ft2",
]
CASES = {"01": "atmos_01_droppedsphere", "02": "atmos_02_tumblingbricknodamping",
         "06": "atmos_06_droppedsphereellipsoidalnowind", "09": "atmos_09_eastwardcannonball"}
GRID = 0.1
OUT = pathlib.Path(__file__).resolve().parent.parent / "examples" / "nesc" / "reference"


def main(source: pathlib.Path) -> None:
    files: dict[str, dict[str, object]] = {}
    for case, folder in CASES.items():
        d = OUT / f"atmos_{case}"
        d.mkdir(parents=True, exist_ok=True)
        for src in sorted((source / folder).glob(f"atmos_{case}_sim_*.csv")):
            raw = src.read_bytes()
            rows = list(csv.reader(raw.decode().splitlines()))
            header = rows[0]
            idx = {}
            for name in COLUMNS:
                if name in header:
                    idx[name] = header.index(name)  # the first of a repeated column
            kept = [n for n in COLUMNS if n in idx]
            out_rows = []
            for r in rows[1:]:
                t = float(r[idx["time"]])
                k = round(t / GRID)
                if abs(t - k * GRID) < 1e-6:  # the 0.1 s grid, shared by every tool
                    out_rows.append([r[idx[n]] for n in kept])
            dst = d / f"sim_{src.stem.rsplit('_', 1)[1]}.csv"
            with dst.open("w", newline="\n") as f:
                w = csv.writer(f, lineterminator="\n")
                w.writerow(kept)
                w.writerows(out_rows)
            files[f"atmos_{case}/{dst.name}"] = {"source": f"{folder}/{src.name}",
                                                 "sha256": hashlib.sha256(raw).hexdigest(),
                                                 "columns": kept, "rows": len(out_rows)}
    prov = provenance(__file__, {}, "copied from the report's published CSV files, trimmed to the compared "
                      "columns and the 0.1 s grid; values unchanged (their text is copied verbatim)")
    prov["command"] = "python tools/import_nesc.py SOURCE_DIR"
    write(OUT / "provenance.json", {
        "provenance": prov,
        "source": "NASA/TM-2015-218675, Six degree-of-freedom (6-DOF) Flight Simulation Check-cases "
                  "(NASA Engineering and Safety Center, 2015), atmospheric cases 1, 2, 6 and 9",
        "units": "the report's: ft, slug, lbf, deg, s (1 ft = 0.3048 m, 1 slug = 14.5939029 kg)",
        "sampling": f"every {GRID} s sample of each tool (the grid all tools share)",
        "files": files,
    })


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python tools/import_nesc.py SOURCE_DIR")
    main(pathlib.Path(sys.argv[1]))
