#!/usr/bin/env python3
"""One full entry (120 km to impact) per case from Python, default scenario: wall time (best of 5) and integrator
work, with the 2 ms output grid (as `quatdyn reentry` writes it). Goal (issue 7): the warhead case well under a
second on one core. Not a test: nothing asserts a time. Run: make bench-python.
"""

from __future__ import annotations

import time

from quatdyn import reentry as rt


def main() -> None:
    print(f"{'case':<8} {'best of 5 (ms)':>15} {'steps':>7} {'rejected':>9} {'rhs':>7} {'samples':>8} {'flight (s)':>11}")
    for case in rt.PRESETS:
        times = []
        for _ in range(5):
            t0 = time.perf_counter()
            res = rt.run(case=case)
            times.append(time.perf_counter() - t0)
        s = res.summary
        print(f"{case:<8} {min(times) * 1e3:>15.1f} {int(s['n_steps']):>7} {int(s['n_rejected']):>9} "
              f"{int(s['n_rhs']):>7} {len(res):>8} {s['flight_time']:>11.2f}")


if __name__ == "__main__":
    main()
