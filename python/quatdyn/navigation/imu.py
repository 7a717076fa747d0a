"""The IMU's errors: a seeded error model that turns exact increments into a sensor's, three grade presets, and
the Allan deviation of a record with its noise terms identified from the slopes.

Model, per axis (Groves 2013, §4.4; IEEE Std 952-1997 for the Allan terms): measured = (I + M)·true + bias·dt +
noise, with M the scale factors on the diagonal and the misalignments off it (1σ each, drawn once); the bias a
turn-on constant (τ = ∞) or a first-order Gauss–Markov process of 1σ σ_b and correlation time τ, discretized
exactly, b ← e^(−dt/τ) b + σ_b √(1 − e^(−2dt/τ)) n; a rate random walk on top; white noise arw·√dt per angle
increment (vrw·√dt per velocity increment); and quantization of the running sums, the residual carried.

Examples
--------
>>> import quatdyn.navigation as nav
>>> s = nav.NavState(45.0, 7.0, 0.0, [0, 0, 0], [1, 0, 0, 0])
>>> imu, _ = nav.imu_from_trajectory(s, [nav.Segment.straight(10.0)], rate_hz=100.0)
>>> noisy, drawn = nav.IMU_GRADES["tactical"].corrupt(imu, seed=1)
>>> noisy.delta_theta_b.shape, sorted(drawn)[:2]
((1000, 3), ['accel_bias', 'accel_matrix'])
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from quatdyn._core.arrays import floats
from quatdyn.errors import InputError
from quatdyn.navigation.strapdown import ImuData

__all__ = ["IMU_GRADES", "AllanDeviation", "ImuErrors", "allan_deviation"]

F64 = NDArray[np.float64]
G0 = 9.80665  # standard gravity, m/s² (CGPM 1901), for µg figures
DEG = math.pi / 180.0


@dataclass(frozen=True)
class ImuErrors:
    """An IMU's error figures (1σ, SI): ``arw`` rad/√s, ``vrw`` m/s/√s, ``gyro_bias`` rad/s, ``accel_bias``
    m/s², their correlation times (s; ∞ = a turn-on constant), rate random walks ``gyro_rrw`` rad/s/√s and
    ``accel_rrw`` m/s²/√s, scale factors (fractions), misalignments (rad), quantization of the increments (rad,
    m/s). ``source`` says where the figures come from.

    >>> e = ImuErrors(arw=1e-4, vrw=1e-3, gyro_bias=1e-5, accel_bias=1e-3, gyro_bias_tau=600.0)
    >>> e.accel_bias_tau, e.gyro_scale
    (inf, 0.0)
    """

    arw: float
    vrw: float
    gyro_bias: float
    accel_bias: float
    gyro_bias_tau: float = math.inf
    accel_bias_tau: float = math.inf
    gyro_rrw: float = 0.0
    accel_rrw: float = 0.0
    gyro_scale: float = 0.0
    accel_scale: float = 0.0
    gyro_misalignment: float = 0.0
    accel_misalignment: float = 0.0
    gyro_quantization: float = 0.0
    accel_quantization: float = 0.0
    source: str = ""

    def __post_init__(self) -> None:
        for name, v in vars(self).items():
            if name == "source":
                continue
            v = float(v)
            if math.isnan(v) or v < 0.0 or (math.isinf(v) and not name.endswith("_tau")):
                raise InputError(f"`{name}` is {v:g}: IMU error figures are finite and ≥ 0 (a τ may be inf)",
                                 argument=name)
            if name.endswith("_tau") and v == 0.0:
                raise InputError(f"`{name}` is 0: a correlation time is positive", argument=name)
            object.__setattr__(self, name, v)

    def corrupt(self, imu: ImuData, seed: int) -> tuple[ImuData, dict[str, F64]]:
        """``imu`` as this sensor reads it, drawn from ``seed`` (the same seed, the same record), and what was
        drawn: the bias histories ``gyro_bias`` and ``accel_bias`` (N, 3) and the matrices I + M
        (``gyro_matrix``, ``accel_matrix``).

        >>> import numpy as np
        >>> imu = ImuData(np.arange(11) * 0.1, np.zeros((10, 3)), np.zeros((10, 3)))
        >>> noisy, drawn = ImuErrors(0.0, 0.0, 0.0, 0.01).corrupt(imu, seed=0)
        >>> bool(np.allclose(noisy.delta_v_b, drawn["accel_bias"] * 0.1))   # a constant bias, nothing else
        True
        """
        rng = np.random.default_rng(np.random.SeedSequence(int(seed)))
        dt = np.diff(imu.t)[:, None]
        n = len(imu)
        out: dict[str, F64] = {}
        readings = []
        for kind, inc, white, sigma_b, tau, rrw, scale, mis, q in (
                ("gyro", imu.delta_theta_b, self.arw, self.gyro_bias, self.gyro_bias_tau, self.gyro_rrw,
                 self.gyro_scale, self.gyro_misalignment, self.gyro_quantization),
                ("accel", imu.delta_v_b, self.vrw, self.accel_bias, self.accel_bias_tau, self.accel_rrw,
                 self.accel_scale, self.accel_misalignment, self.accel_quantization)):
            m = np.eye(3) + np.diag(scale * rng.standard_normal(3))
            off = ~np.eye(3, dtype=bool)
            m[off] += mis * rng.standard_normal(6)
            bias = _gauss_markov(rng, n, dt[:, 0], sigma_b, tau)
            if rrw > 0.0:
                bias = bias + np.cumsum(rrw * np.sqrt(dt) * rng.standard_normal((n, 3)), axis=0)
            y = inc @ m.T + bias * dt + white * np.sqrt(dt) * rng.standard_normal((n, 3))
            if q > 0.0:
                s = np.cumsum(y, axis=0)
                y = np.diff(np.vstack([np.zeros(3), q * np.round(s / q)]), axis=0)
            out[f"{kind}_bias"], out[f"{kind}_matrix"] = bias, m
            readings.append(y)
        return ImuData(imu.t, readings[0], readings[1]), out


def _gauss_markov(rng: np.random.Generator, n: int, dt: F64, sigma: float, tau: float) -> F64:
    b = np.empty((n, 3))
    b0 = sigma * rng.standard_normal(3)
    if math.isinf(tau) or sigma == 0.0:
        b[:] = b0
        return b
    a = np.exp(-dt / tau)
    w = sigma * np.sqrt(1.0 - a * a)[:, None] * rng.standard_normal((n, 3))
    b[0] = b0
    for k in range(1, n):  # a first-order recursion; n is at most ~1e7 and this is numpy per row
        b[k] = a[k] * b[k - 1] + w[k]
    return b


#: Representative grades, after Groves (2013) Tables 4.1–4.3 and the datasheets named in ``source``.
IMU_GRADES: dict[str, ImuErrors] = {
    "consumer": ImuErrors(arw=0.6 * DEG / 60, vrw=300e-6 * G0, gyro_bias=180 * DEG / 3600, accel_bias=5e-3 * G0,
                          gyro_bias_tau=300.0, accel_bias_tau=300.0, gyro_scale=1e-3, accel_scale=1e-3,
                          gyro_misalignment=1e-3, accel_misalignment=1e-3,
                          source="MEMS of the InvenSense MPU-9250 class after calibration: 0.01 °/s/√Hz, 300 µg/√Hz "
                                 "(datasheet noise densities), 180 °/h and 5 mg residual biases"),
    "tactical": ImuErrors(arw=0.125 * DEG / 60, vrw=0.065 / 60, gyro_bias=1.0 * DEG / 3600, accel_bias=1e-3 * G0,
                          gyro_bias_tau=3600.0, accel_bias_tau=3600.0, gyro_scale=150e-6, accel_scale=300e-6,
                          source="ring-laser tactical grade of the Honeywell HG1700 class: 0.125 °/√h, 0.065 m/s/√h, "
                                 "1 °/h, 1 mg (Groves Table 4.1: tactical 1–100 °/h, 1–10 mg)"),
    "navigation": ImuErrors(arw=0.002 * DEG / 60, vrw=30e-6 * G0, gyro_bias=0.01 * DEG / 3600, accel_bias=50e-6 * G0,
                            gyro_scale=5e-6, accel_scale=50e-6,
                            source="navigation grade (Groves Table 4.1: aviation 0.01 °/h, 30–100 µg; "
                                   "0.002 °/√h, 30 µg/√Hz)"),
}


@dataclass(frozen=True)
class AllanDeviation:
    """The overlapping Allan deviation ``adev`` (rad/s, or m/s² for accelerometers) at cluster times ``tau`` (s),
    its log-log ``slope`` at each, and the terms read off it (IEEE Std 952-1997 Annex C): ``arw`` (from the
    −½ slope at τ = 1 s), ``bias_instability`` (the floor / 0.664) and ``rrw`` (from the +½ slope at τ = 3 s);
    NaN where the record shows no such slope.

    >>> import numpy as np
    >>> ad = allan_deviation(np.random.default_rng(1).standard_normal(10_000) * 0.1, 0.01)
    >>> ad.tau[0], bool(ad.slope[0] < 0)
    (np.float64(0.01), True)
    """

    tau: F64
    adev: F64
    slope: F64
    arw: float
    bias_instability: float
    rrw: float


def allan_deviation(increments: Any, dt: float, points: int = 60) -> AllanDeviation:
    """The overlapping Allan deviation of increments (N,) or (N, k) sampled every ``dt`` s (of the rate
    Δθ/dt), at ``points`` log-spaced cluster sizes up to N/4 (per column for (N, k); the terms of column 0).

    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> ad = allan_deviation(1e-3 * np.sqrt(0.01) * rng.standard_normal(200_000), 0.01)
    >>> round(ad.arw / 1e-3, 2)      # white noise of 1e-3 rad/√s reads back as its ARW
    1.0
    """
    x = floats(increments, "increments")
    if x.ndim == 1:
        x = x[:, None]
    d = float(dt)
    if not (math.isfinite(d) and d > 0.0) or x.ndim != 2 or len(x) < 16:
        raise InputError("allan_deviation needs at least 16 increments and dt > 0", argument="increments")
    if not np.isfinite(x).all():
        raise InputError("`increments` holds NaN or infinity", argument="increments")
    theta = np.vstack([np.zeros(x.shape[1]), np.cumsum(x, axis=0)])
    n = len(x)
    ms = np.unique(np.round(np.logspace(0, math.log10(max(n // 4, 1)), points)).astype(int))
    adev = np.empty((len(ms), x.shape[1]))
    for i, m in enumerate(ms):
        dd = theta[2 * m:] - 2.0 * theta[m:-m] + theta[:-2 * m]
        adev[i] = np.sqrt(np.mean(dd * dd, axis=0) / (2.0 * (m * d) ** 2))
    tau = ms * d
    a0 = adev[:, 0]
    slope = np.gradient(np.log(a0), np.log(tau))
    def line(s: float, at: float) -> float:
        sel = np.abs(slope - s) < 0.1
        if not sel.any():
            return math.nan
        # the value at τ = at of the slope-s line through the points with that local slope
        return float(np.exp(np.median(np.log(a0[sel]) - s * np.log(tau[sel] / at))))
    rrw = line(0.5, 3.0)
    return AllanDeviation(tau, adev if x.shape[1] > 1 else a0, slope, line(-0.5, 1.0), float(a0.min() / 0.664),
                          rrw)
