"""quatdyn.report: one self-contained HTML page per study at its stable path — scenario, mass properties, summary
table, PNG plots and the interactive 3D animation (plotly.js inlined, images as data URIs), so it opens with no
network: the attitude pages of :mod:`quatdyn.views.report`, the flights' of :mod:`quatdyn.studies.flight_views`.

``write_reentry_views`` is what ``quatdyn reentry --report`` and ``quatdyn view`` run for flights: the PNG plots,
the GIF (and MP4 when an ffmpeg is found) per case, and ``report.html``.

Examples
--------
>>> import quatdyn.report as report
>>> report.VIDEO_CHOICES
('auto', 'gif', 'mp4', 'all', 'none')
"""

from quatdyn.studies.flight_views import reentry_report, write_reentry_views
from quatdyn.views import report as _report
from quatdyn.views.report import attitude_report, check_view_options, result_kind, write_attitude_views

__all__ = ["VIDEO_CHOICES", "attitude_report", "check_view_options", "reentry_report", "result_kind",
           "write_attitude_views", "write_reentry_views"]

#: the ``video`` choices of the views: auto (GIF, and MP4 when an ffmpeg is found), gif, mp4, all or none
VIDEO_CHOICES = _report.VIDEO_CHOICES
