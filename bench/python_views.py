#!/usr/bin/env python3
"""How long the pictures of one entry take (issue 8: a whole entry animates in seconds): overlaid PNGs and the
per-case dashboard, the GIF and MP4 of the default 150 frames, the interactive figure and report.html. Wall time,
one run each (matplotlib rendering dominates). Not a test: nothing asserts a time. Run: make bench-python.
"""

from __future__ import annotations

import pathlib
import tempfile
import time

from quatdyn import plotting, reentry as rt, report, viz


def _time(label: str, f: object, *args: object, **kw: object) -> object:
    t0 = time.perf_counter()
    out = f(*args, **kw)  # type: ignore[operator]
    print(f"{label:<44} {time.perf_counter() - t0:8.2f} s")
    return out


def main() -> None:
    res = rt.run(case="warhead")
    print(f"warhead entry: {res.summary['flight_time']:.1f} s of flight, {len(res)} samples")
    with tempfile.TemporaryDirectory() as tmp:
        d = pathlib.Path(tmp)
        _time("PNG plots (8 overlaid + 1 dashboard)", plotting.plot_reentry, [res], d)
        scene = viz.reentry_scene(res)
        _time(f"GIF, {len(scene.frames)} frames 640x480", viz.write_animation, scene, gif=d / "a.gif")
        if viz.ffmpeg_executable():
            _time(f"MP4, {len(scene.frames)} frames 640x480", viz.write_animation, scene, mp4=d / "a.mp4")
            _time("GIF + MP4 from one rendering", viz.write_animation, scene, gif=d / "b.gif", mp4=d / "b.mp4")
            print(f"{'sizes (GIF, MP4)':<44} {(d / 'b.gif').stat().st_size / 1e6:6.2f} MB "
                  f"{(d / 'b.mp4').stat().st_size / 1e6:6.2f} MB")
        else:
            print("no ffmpeg: MP4 not timed")
        fig = _time("plotly figure", viz.plotly_animation, scene)
        del fig
        page = _time("report.html (figure + page)", report.reentry_report, [res], d / "report.html")
        print(f"{'report size':<44} {page.stat().st_size / 1e6:6.2f} MB")  # type: ignore[attr-defined]


if __name__ == "__main__":
    main()
