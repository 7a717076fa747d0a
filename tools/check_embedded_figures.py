"""The f32 figures of docs/embedded.md ("Single precision: the norm, the gain and the step"), checked against the
C example that makes them: examples/c/attitude.c, run at one hour of 0.01 s steps and at 10⁷ steps of 0.01 s and
0.001 s. Every number in those two tables must equal the example's output rounded to the digits the table
prints. Run by `make test-c`:

    python3 tools/check_embedded_figures.py crates/quatdyn-c/target/ffi/attitude docs/embedded.md
"""

import re
import subprocess
import sys
from decimal import Decimal

# table row label in the docs -> the example's method label
METHODS = {
    "exact step": "exact step",
    "exact step, then `qd_quat_normalize_f`": "exact + normalize",
    "exact + normalize": "exact + normalize",
    "RK4, k = 0 (no term)": "RK4, k = 0 /s",
    "RK4, k = 0": "RK4, k = 0 /s",
    "RK4, k = 0.1 /s": "RK4, k = 0.1 /s",
    "RK4, k = 1 /s": "RK4, k = 1 /s",
    "RK4, k = 10 /s": "RK4, k = 10 /s",
    "RK4 in double, k = 1 /s": "RK4 in double, k = 1",
}


def run(binary: str, *args: str) -> dict[str, list[float | None]]:
    out = subprocess.run([binary, *args], check=True, capture_output=True, text=True).stdout
    rows: dict[str, list[float | None]] = {}
    for line in out.splitlines()[2:]:
        label = line[:22].strip()
        cells = line[22:].split()
        if not label or not cells:
            continue
        nums: list[float | None] = [float(c) for c in cells]
        if len(nums) == 2:  # the double row prints no excursion
            nums = [nums[0], None, nums[1]]
        rows[label] = nums
    return rows


def number(cell: str) -> tuple[float, Decimal] | None:
    """The value and its last printed digit's unit, from a table cell (−, ″ and empty cells handled)."""
    c = cell.strip().replace("−", "-").replace("″", "")
    if not c:
        return None
    m = re.fullmatch(r"(-?\d+(?:\.(\d+))?)(?:e(-?\d+))?", c)
    if not m:
        raise ValueError(f"not a number: {cell!r}")
    decimals = len(m.group(2) or "")
    exp = int(m.group(3) or 0)
    return float(c), Decimal(10) ** (exp - decimals)


def table(text: str, caption: str) -> list[list[str]]:
    start = text.index(caption)
    lines = text[start:].splitlines()
    rows, seen = [], False
    for line in lines[1:]:
        if line.startswith("|"):
            seen = True
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if not set(cells[0]) <= set("-") and not cells[0].startswith("method"):
                rows.append(cells)
        elif seen:
            break
    return rows


def agree(doc: str, value: float | None, where: str, errors: list[str]) -> None:
    parsed = number(doc)
    if parsed is None:
        return
    if value is None:
        errors.append(f"{where}: the docs print {doc} where the example prints nothing")
        return
    shown, unit = parsed
    if abs(Decimal(repr(value)) - Decimal(repr(shown))) > unit / 2 + Decimal("1e-15"):
        errors.append(f"{where}: the docs print {doc}, the example gives {value:.6g}")


def main() -> int:
    binary, doc_path = sys.argv[1], sys.argv[2]
    text = open(doc_path, encoding="utf-8").read()
    hour = run(binary)
    long_01 = run(binary, "10000000", "0.01")
    long_001 = run(binary, "10000000", "0.001")
    errors: list[str] = []
    checked = 0
    for cells in table(text, "One hour, 3.6·10⁵ steps"):
        got = hour[METHODS[cells[0]]]
        for k in range(3):
            agree(cells[1 + k], got[k], f"one hour, {cells[0]}, column {k + 1}", errors)
            checked += 1
    for cells in table(text, "10⁷ RK4 steps"):
        for half, got_rows in ((0, long_01), (1, long_001)):
            got = got_rows[METHODS[cells[0]]]
            for k in range(3):
                agree(cells[1 + 3 * half + k], got[k], f"10⁷ steps, {cells[0]}, {'0.01' if half == 0 else '0.001'} s, "
                      f"column {k + 1}", errors)
                checked += 1
    for e in errors:
        print(f"check_embedded_figures: {e}", file=sys.stderr)
    print(f"docs/embedded.md f32 figures: {checked} cells against examples/c/attitude.c, {len(errors)} disagree")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
