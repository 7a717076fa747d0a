"""quatdyn.viz: the motion seen in 3D at its stable path — the body drawn in the velocity frame (re-entry) or the
reference frame (attitude), as GIF/MP4 (matplotlib + Pillow, ffmpeg for MP4) and as an interactive plotly
animation: the scenes and writers of :mod:`quatdyn.views.viz`, the flights' scenes of
:mod:`quatdyn.studies.flight_scenes`.

Examples
--------
>>> import quatdyn.reentry as reentry
>>> import quatdyn.viz as viz
>>> scene = viz.reentry_scene(reentry.run(case="warhead"), n_frames=20)
>>> scene.frame_name, len(scene.frames)
('w', 20)
"""

from quatdyn.studies.flight_scenes import (exaggerate_swing, flight_scene, nose_rosette_deg, reentry_scene,
                                           velocity_frame_attitude)
from quatdyn.views.viz import (Scene, attitude_scene, box_mesh, equivalent_box, ffmpeg_executable, plotly_animation,
                               sphere_cone_mesh, write_animation)

__all__ = ["Scene", "attitude_scene", "box_mesh", "equivalent_box", "exaggerate_swing", "ffmpeg_executable",
           "flight_scene", "nose_rosette_deg", "plotly_animation", "reentry_scene", "sphere_cone_mesh",
           "velocity_frame_attitude", "write_animation"]
