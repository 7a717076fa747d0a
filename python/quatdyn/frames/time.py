"""Time scales and the Earth's rotation angle: an Epoch in UTC/TAI/TT/UT1, the ERA, GMST and GAST (IERS Conventions
2010, ch. 5)."""

from __future__ import annotations

import datetime as _dt
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from quatdyn import _quatdyn as _k
from quatdyn.errors import InputError
from quatdyn.frames._common import F64, _scale, _stack



# time -------------------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Epoch:
    """Instants as two-part Julian dates in TT and UT1, arrays of shape (...). Build with :meth:`from_utc`.

    ``ut1_assumed`` is True where ΔUT1 was not given (then UT1 = UTC, up to 0.9 s off: 13.5″ of Earth rotation).

    Examples
    --------
    >>> import quatdyn.frames as fr
    >>> e = fr.Epoch.from_utc("2024-03-20T12:00:00", ut1_minus_utc=-0.0103)
    >>> round(float(e.jd_tt), 6), e.ut1_assumed                    # TT = UTC + 37 s + 32.184 s
    (2460390.000801, False)
    """

    tt1: F64
    tt2: F64
    ut1_1: F64
    ut1_2: F64
    ut1_assumed: bool

    @classmethod
    def from_utc(cls, utc: Any, *, ut1_minus_utc: ArrayLike | None = None,
                 tai_minus_utc: ArrayLike | None = None) -> Epoch:
        """From UTC: a ``datetime`` (naive = UTC), an ISO string, numpy ``datetime64`` (arrays too).

        ΔUT1 = UT1 − UTC (s) comes from IERS Bulletin A; without it 0 is used and a warning is issued.
        TAI − UTC defaults to the built-in leap-second table (1972 to the 2017 step, that value after it); before
        1972 give it. Years 1000 to 2999 are accepted (the precession-nutation models' span).

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.frames as fr
        >>> e = fr.Epoch.from_utc(np.array(["2024-01-01T00:00", "2024-07-01T00:00"], dtype="datetime64[s]"),
        ...                       ut1_minus_utc=[-0.01, -0.02])
        >>> e.shape, np.round((e.jd_tt - e.jd_ut1) * 86400.0, 3)           # TT − UT1 (s)
        ((2,), array([69.194, 69.204]))
        """
        t = np.asarray(np.datetime64(utc) if isinstance(utc, (str, _dt.datetime)) else utc)
        if not np.issubdtype(t.dtype, np.datetime64):
            raise InputError(f"`utc` must be datetimes, ISO strings or datetime64, got {t.dtype}")
        if np.any(np.isnat(t)):
            raise InputError("`utc` contains NaT")
        # in the input's own unit (seconds at least): datetime64[ns] ends in 2262 and its distance from 1858 in
        # 2152, where the nanoseconds since the MJD epoch overflowed into a 2015 date
        unit = np.datetime_data(t.dtype)[0]
        if unit not in ("s", "ms", "us", "ns", "ps", "fs", "as"):
            t, unit = t.astype("datetime64[s]"), "s"
        since = t - np.datetime64("1858-11-17T00:00:00").astype(f"datetime64[{unit}]")
        day = np.timedelta64(1, "D").astype(f"timedelta64[{unit}]")
        mjd = np.floor_divide(since, day).astype(np.int64)
        frac_s = (since - mjd * day) / np.timedelta64(1, "s")
        assumed = ut1_minus_utc is None
        if ut1_minus_utc is None:
            warnings.warn("UT1 - UTC not given: using 0 s (Earth rotation angle off by up to 13.5 arcsec); pass "
                          "ut1_minus_utc from IERS Bulletin A", stacklevel=2)
            ut1_minus_utc = 0.0
        dat = np.nan if tai_minus_utc is None else tai_minus_utc
        e = _k.epochs_from_utc(_stack(mjd.astype(np.float64), frac_s, ut1_minus_utc, dat))
        return cls(e[..., 0].copy(), e[..., 1].copy(), e[..., 2].copy(), e[..., 3].copy(), assumed)

    @classmethod
    def from_tt_jd(cls, jd_tt: ArrayLike, ut1_minus_tt: ArrayLike) -> Epoch:
        """From a TT Julian date (one part) and UT1 − TT in seconds (≈ −69.2 s in 2025).

        Examples
        --------
        >>> import quatdyn.frames as fr
        >>> e = fr.Epoch.from_tt_jd(2451545.0, -63.8)                    # J2000.0
        >>> round(float(e.jd_tt), 9), round(float((e.ut1_2 - e.tt2) * 86400.0), 6)   # the parts keep the µs
        (2451545.0, -63.8)
        """
        jd = np.asarray(jd_tt, dtype=np.float64)
        j1 = np.floor(jd - 0.5) + 0.5
        j2 = jd - j1
        u = j2 + np.asarray(ut1_minus_tt, dtype=np.float64) / 86_400.0
        j1, j2, u = np.broadcast_arrays(j1, j2, u)
        return cls(j1.copy(), j2.copy(), j1.copy(), u.copy(), False)

    @property
    def shape(self) -> tuple[int, ...]:
        """The shape of the array of instants (``()`` for one)."""
        return tuple(np.shape(self.tt1))

    @property
    def jd_tt(self) -> F64:
        """TT Julian date (one part; use tt1 + tt2 for full precision)."""
        return np.asarray(self.tt1 + self.tt2, dtype=np.float64)

    @property
    def jd_ut1(self) -> F64:
        """UT1 Julian date (one part)."""
        return np.asarray(self.ut1_1 + self.ut1_2, dtype=np.float64)

    def _packed(self) -> F64:
        return _stack(self.tt1, self.tt2, self.ut1_1, self.ut1_2)

    def plus_seconds(self, seconds: ArrayLike) -> Epoch:
        """The instants ``seconds`` later (SI seconds added to TT and to UT1 alike); broadcasts.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.frames as fr
        >>> e = fr.Epoch.from_tt_jd(2451545.0, -63.8).plus_seconds(np.array([0.0, 43200.0]))
        >>> e.jd_tt
        array([2451545. , 2451545.5])
        """
        d = np.asarray(seconds, dtype=np.float64) / 86_400.0
        a, b, c, e = np.broadcast_arrays(self.tt1, self.tt2 + d, self.ut1_1, self.ut1_2 + d)
        return Epoch(a.copy(), b.copy(), c.copy(), e.copy(), self.ut1_assumed)


def earth_rotation_angle(epoch: Epoch, deg: bool = False) -> F64:
    """Earth rotation angle (IERS 2010 eq. 5.15).

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.frames as fr
    >>> e = fr.Epoch.from_tt_jd(2451545.0, 0.0)                      # UT1 = J2000.0 exactly
    >>> round(float(fr.earth_rotation_angle(e, deg=True)), 9)        # θ = 2π·0.7790572732640 (IERS 2010 eq. 5.15)
    280.460618375
    """
    return _k.sidereal(epoch._packed(), 0) / _scale(deg)


def gmst(epoch: Epoch, deg: bool = False) -> F64:
    """Greenwich mean sidereal time, IAU 2006.

    Examples
    --------
    >>> import quatdyn.frames as fr
    >>> e = fr.Epoch.from_tt_jd(2451545.0, -63.8)
    >>> round(float(fr.gmst(e, deg=True)), 6)
    280.194061
    """
    return _k.sidereal(epoch._packed(), 1) / _scale(deg)


def gast(epoch: Epoch, deg: bool = False) -> F64:
    """Greenwich apparent sidereal time, IAU 2006/2000B.

    Examples
    --------
    >>> import quatdyn.frames as fr
    >>> e = fr.Epoch.from_tt_jd(2451545.0, -63.8)
    >>> round(float(fr.gast(e, deg=True) - fr.gmst(e, deg=True)) * 3600, 3)     # the equation of the equinoxes (″)
    -12.78
    """
    return _k.sidereal(epoch._packed(), 2) / _scale(deg)
