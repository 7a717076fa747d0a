"""Code size of quatdyn's C ABI for a bare-metal target (docs/embedded.md): the LTO'd library object in the static
archive, split by exported function, read from the ELF symbol table with `readelf -sW` (binutils) and the
section sizes with `size -A`.

    python3 tools/c_abi_size.py crates/quatdyn-c/target/thumbv7em-none-eabihf/release/libquatdyn_c.a

Prints the library object's text, the exported functions by family and precision, the code they share (inlined
core helpers, libm) and the compiler-builtins routines it calls (soft double on a single-precision FPU). With
llvm-objdump on the PATH it also prints each exported function's stack frame: the sum of the `sub sp`
immediates in its prologue (its own frame; out-of-line callees add theirs).
"""

import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

FAMILIES = [
    ("quaternion algebra and rotation", ("qd_quat_mul", "qd_quat_conj", "qd_quat_normalize", "qd_quat_rotate",
                                         "qd_quat_transform", "qd_quat_slerp")),
    ("conversions (matrix, Euler, YPR, rotation vector)", ("qd_quat_to_", "qd_quat_from_")),
    ("attitude steps (exact, RK4)", ("qd_attitude_",)),
    ("Euler's equations, coupled step", ("qd_inertia_", "qd_euler_step", "qd_rigid_step")),
    ("Kalman (Joseph, U-D)", ("qd_kf_", "qd_ud_")),
]


def symbols(obj: Path) -> list[tuple[str, int, str, str]]:
    out = subprocess.run(["readelf", "-sW", str(obj)], check=True, capture_output=True, text=True).stdout
    rows = []
    for line in out.splitlines():
        f = line.split()
        if len(f) >= 8 and f[3] in ("FUNC", "NOTYPE", "OBJECT"):
            rows.append((f[7], int(f[2], 0) if f[2].startswith("0x") else int(f[2]), f[3], f[6]))
    return rows


def main() -> int:
    if len(sys.argv) != 2:
        print("usage: c_abi_size.py ARCHIVE", file=sys.stderr)
        return 2
    archive = Path(sys.argv[1]).resolve()
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run(["ar", "x", str(archive)], cwd=tmp, check=True)
        objs = sorted(Path(tmp).glob("quatdyn_c*.o"))
        if len(objs) != 1:
            print(f"c_abi_size: expected one LTO'd quatdyn_c object in {archive}, found {len(objs)}", file=sys.stderr)
            return 1
        obj = objs[0]
        size = subprocess.run(["size", "-A", str(obj)], check=True, capture_output=True, text=True).stdout
        text = sum(int(m.group(1)) for m in re.finditer(r"^\.text\S*\s+(\d+)", size, re.M))
        rodata = sum(int(m.group(1)) for m in re.finditer(r"^\.rodata\S*\s+(\d+)", size, re.M))
        syms = symbols(obj)
        funcs = {n: s for n, s, t, ndx in syms if t == "FUNC" and ndx != "UND"}
        undefined = sorted({n for n, s, t, ndx in syms if ndx == "UND" and n})
        # sizes of the compiler-builtins routines the object calls, from the archive's other members
        builtins = 0
        for other in Path(tmp).glob("*.o"):
            if other == obj:
                continue
            for n, s, t, ndx in symbols(other):
                if t == "FUNC" and ndx != "UND" and n in undefined:
                    builtins += s
                    undefined.remove(n)
        frames = prologue_frames(obj)
    exported = {n: s for n, s in funcs.items() if n.startswith("qd_")}
    print(f"{archive.name}: library object .text {text} B, .rodata {rodata} B; {len(exported)} exported functions")
    print(f"{'family':<52} {'f32 (B)':>9} {'f64 (B)':>9}")
    for name, prefixes in FAMILIES:
        f32 = sum(s for n, s in exported.items() if n.startswith(prefixes) and n.endswith("_f"))
        f64 = sum(s for n, s in exported.items() if n.startswith(prefixes) and n.endswith("_d"))
        print(f"{name:<52} {f32:>9} {f64:>9}")
    shared = sum(s for n, s in funcs.items() if not n.startswith("qd_"))
    print(f"{'shared (core helpers and libm, not inlined)':<52} {shared:>19}")
    print(f"{'compiler-builtins routines called (soft double, mem*)':<52} {builtins:>19}")
    if frames:
        print("stack frame of the entry (B), largest first:")
        names = sorted({n[:-2] for n in frames if n.startswith("qd_") and n[-2:] in ("_f", "_d")},
                       key=lambda b: -max(frames.get(b + "_f", 0), frames.get(b + "_d", 0)))
        for b in names[:10]:
            print(f"  {b:<28} f32 {frames.get(b + '_f', 0):>6}   f64 {frames.get(b + '_d', 0):>6}")
    return 0


def prologue_frames(obj: Path) -> dict[str, int]:
    """The `sub sp` immediates in the first instructions of each function, summed (Thumb-2 disassembly)."""
    tool = shutil.which("llvm-objdump")
    if tool is None:
        return {}
    out = subprocess.run([tool, "-d", "--triple=thumbv7em-none-eabihf", str(obj)], capture_output=True,
                         text=True).stdout
    frames: dict[str, int] = {}
    name, count = None, 0
    for line in out.splitlines():
        head = re.match(r"^[0-9a-f]+ <(.+)>:$", line)
        if head:
            name, count = head.group(1), 0
            continue
        count += 1
        if name and count < 16:
            m = re.search(r"\bsub(?:w|\.w)?\s+sp,\s*(?:sp,\s*)?#(\d+)", line)
            if m:
                frames[name] = frames.get(name, 0) + int(m.group(1))
    return frames


if __name__ == "__main__":
    sys.exit(main())
