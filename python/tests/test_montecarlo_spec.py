"""The Monte Carlo spec: every bad input refused before anything runs or is written; run i's inputs a function of
(seed, i, spec) only; each distribution checked against scipy.stats' own CDF (Kolmogorov–Smirnov) and the
copula against the closed-form rank correlation of a bivariate normal."""

from __future__ import annotations

import math
import pathlib
import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats

from mc_cases import FAST
from quatdyn import _quatdyn as _k
from quatdyn import montecarlo as mc
from quatdyn.studies.montecarlo.spec import load



def study(mc_table: str = "", dispersions: str = "", base: str = FAST) -> str:
    return f"{base}\n[montecarlo]\n{mc_table}\n{dispersions}"


GAMMA = """
[dispersion.gamma]
key = "entry.flight_path_angle"
distribution = "normal"
sigma = "0.1 deg"
"""

# (dispersion tables or [montecarlo] lines, the message's key phrase)
BAD = [
    (GAMMA.replace("entry.flight_path_angle", "entry.flight_path_angel"),
     "did you mean `entry.flight_path_angle`"),
    ('[dispersion.m]\nkey = "vehicle.component.warhed.mass"\ndistribution = "normal"\nsigma = "1 kg"\n',
     "did you mean `vehicle.component.warhead.mass`"),
    (GAMMA.replace('"0.1 deg"', '"-0.1 deg"'), "dispersion.gamma.sigma: must be > 0"),
    (GAMMA.replace('"0.1 deg"', '"0.1 m"'), "is a length, expected an angle"),
    (GAMMA.replace('"0.1 deg"', "0.1"), "expected a quantity with a unit"),
    (GAMMA + 'low = "-20 deg"\nhigh = "-30 deg"\n', "low (-20 deg) must be below high (-30 deg)"),
    (GAMMA + 'low = "10 deg"\nhigh = "11 deg"\n', "holds no probability"),
    ('[dispersion.s]\nkey = "entry.speed"\ndistribution = "uniform"\nlow = "7 km/s"\nhigh = "7 km/s"\n',
     "must be below high"),
    ('[dispersion.s]\nkey = "entry.speed"\ndistribution = "gamma"\n', "expected one of normal, uniform"),
    ('[dispersion.s]\nkey = "entry.speed"\ndistribution = "normal"\nsigma = "1 m/s"\nwidth = 2\n',
     "width not used by a normal"),
    ('[dispersion.s]\nkey = "entry.speed"\ndistribution = "triangular"\nlow = "6 km/s"\nhigh = "6.5 km/s"\n',
     "the mode"),
    ('[dispersion.d]\nkey = "atmosphere.density_scale"\ndistribution = "lognormal"\nsigma_log = -1\n',
     "dispersion.d.sigma_log: must be a number > 0"),
    ('[dispersion.d]\nkey = "atmosphere.density_scale"\ndistribution = "choice"\nvalues = [0.9, 1.1]\n'
     'probabilities = [0.5, 0.6]\n', "sum to 1"),
    ('[dispersion.a]\nkey = "attitude.rotation_error"\ndistribution = "cone"\n', "needs `half_angle`"),
    ('[dispersion.c]\nkey = "vehicle.cg_offset"\ndistribution = "normal"\nsigma = ["1 mm"]\n',
     "one value or 2 (y, z)"),
    (GAMMA + GAMMA.replace("gamma", "gamma2"), "already dispersed by dispersion.gamma"),
    ('[dispersion.mass]\nkey = "vehicle.component.warhead.mass"\ndistribution = "normal"\nsigma = "1 kg"\n',
     "column `mass` that the runs table already has"),
    ('[dispersion.m]\nkey = "integrator.method"\ndistribution = "choice"\nvalues = [1]\n', "not a numeric"),
]

BAD_MC = [
    ("runs = 0", "montecarlo.runs: must be >= 1"),
    ("runs = -5", "montecarlo.runs: must be >= 1"),
    ("runs = 2.5", "expected an integer"),
    ("chunk = 0", "montecarlo.chunk: must be >= 1"),
    ('sampling = "halton"', "expected one of random, lhs, sobol"),
    ("rns = 10", "did you mean `runs`"),
    ("keep_histories = [99]\nruns = 10", "run id 99"),
    ('correlation = { names = ["gamma", "speed"], matrix = [[1, 0.5], [0.5, 1]] }', "no dispersion named 'speed'"),
    ('correlation = { names = ["gamma", "spd"], matrix = [[1, 0.5], [0.5, 1]] }', "did you mean `sped`"),
    ('correlation = { names = ["gamma", "sped"], matrix = [[1, 0.5], [0.4, 1]] }', "symmetric"),
    ('correlation = { names = ["gamma", "sped"], matrix = [[1, 1.5], [1.5, 1]] }', "|ρ| <= 1"),
    ('correlation = { names = ["gamma", "sped"], matrix = [[2, 0], [0, 1]] }', "ones on the diagonal"),
    ('correlation = { names = ["gamma", "sped"], matrix = [[1, 0, 0], [0, 1, 0]] }', "must be 2×2"),
    ('correlation = { names = ["gamma", "sped", "alt"], matrix = [[1, 0.9, 0.9], [0.9, 1, -0.9], [0.9, -0.9, 1]] }',
     "not positive definite"),
]
SPEED = '[dispersion.sped]\nkey = "entry.speed"\ndistribution = "normal"\nsigma = "5 m/s"\n' \
        '[dispersion.alt]\nkey = "entry.altitude"\ndistribution = "normal"\nsigma = "100 m"\n'


@pytest.mark.parametrize("tables, phrase", BAD, ids=[b[1][:30] for b in BAD])
def test_bad_dispersion_is_refused_before_anything_is_written(tmp_path: pathlib.Path, tables: str,
                                                               phrase: str) -> None:
    out = tmp_path / "study"
    with pytest.raises(mc.SpecError, match=None) as e:
        mc.run(study("runs = 4", tables), out=out)
    assert phrase in str(e.value), str(e.value)
    assert not out.exists()


@pytest.mark.parametrize("line, phrase", BAD_MC, ids=[b[1][:30] for b in BAD_MC])
def test_bad_montecarlo_settings_are_refused(tmp_path: pathlib.Path, line: str, phrase: str) -> None:
    out = tmp_path / "study"
    with pytest.raises(mc.SpecError) as e:
        mc.run(study(line, GAMMA + SPEED), out=out)
    assert phrase in str(e.value), str(e.value)
    assert not out.exists()


def test_runs_argument_is_checked_like_the_file(tmp_path: pathlib.Path) -> None:
    with pytest.raises(mc.SpecError, match="montecarlo.runs: must be >= 1"):
        mc.run(study("", GAMMA), runs=0, out=tmp_path / "s")
    assert not (tmp_path / "s").exists()


def test_cli_refuses_a_bad_spec_with_one_line_and_exit_2(tmp_path: pathlib.Path, capsys) -> None:
    from quatdyn.cli import main

    f = tmp_path / "bad.toml"
    f.write_text(study("runs = 3", GAMMA.replace("sigma", "sigm")), encoding="utf-8")
    assert main(["montecarlo", str(f), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("quatdyn: error: ") and "sigm not used" in err[0]
    assert not (tmp_path / "o").exists()


def all_kinds() -> str:
    return study("runs = 4000\nseed = 11", """
[dispersion.n]
key = "entry.speed"
distribution = "normal"
sigma = "10 m/s"
[dispersion.tn]
key = "entry.flight_path_angle"
distribution = "normal"
sigma = "1 deg"
low = "-25.5 deg"
high = "-23 deg"
[dispersion.u]
key = "entry.heading"
distribution = "uniform"
half_width = "0.5 deg"
[dispersion.t]
key = "vehicle.window.thickness"
distribution = "triangular"
low = "18 mm"
high = "23 mm"
[dispersion.ln]
key = "atmosphere.density_scale"
distribution = "lognormal"
sigma_log = 0.1
[dispersion.lnm]
key = "vehicle.component.warhead.mass"
distribution = "lognormal"
mean = "120 kg"
sigma = "3 kg"
[dispersion.ch]
key = "aerodynamics.roll_damping"
distribution = "choice"
values = [-0.01, 0.0, 0.02]
probabilities = [0.2, 0.5, 0.3]
[dispersion.cg]
key = "vehicle.cg_offset"
distribution = "normal"
sigma = ["1 mm", "2 mm"]
[dispersion.att]
key = "attitude.rotation_error"
distribution = "normal"
sigma = ["0.1 deg", "0.5 deg", "1 deg"]
""")


@pytest.mark.parametrize("sampling", ["random", "lhs", "sobol"])
def test_each_distribution_follows_its_scipy_cdf(sampling: str) -> None:
    s = load(all_kinds(), sampling=sampling)
    x = dict(zip(s.columns, s.inputs(0, s.runs).T))
    deg = math.pi / 180
    cdfs = {
        "n": stats.norm(7000.0, 10.0).cdf,
        "tn": stats.truncnorm((-25.5 + 25) / 1, (-23 + 25) / 1, loc=-25 * deg, scale=deg).cdf,
        "u": stats.uniform(89.5 * deg, deg).cdf,
        "t": stats.triang((20e-3 - 18e-3) / 5e-3, loc=18e-3, scale=5e-3).cdf,  # mode: the preset's 20 mm
        "ln": stats.lognorm(0.1, scale=1.0).cdf,
        "lnm": stats.lognorm(math.sqrt(math.log1p((3 / 120) ** 2)),
                             scale=120 * math.exp(-math.log1p((3 / 120) ** 2) / 2)).cdf,
        "cg_y": stats.norm(0, 1e-3).cdf, "cg_z": stats.norm(0, 2e-3).cdf,
        "att_x": stats.norm(0, 0.1 * deg).cdf, "att_y": stats.norm(0, 0.5 * deg).cdf,
        "att_z": stats.norm(0, 1 * deg).cdf,
    }
    for name, cdf in cdfs.items():
        p = stats.kstest(x[name], cdf).pvalue
        assert p > 1e-3, (name, p)
    # LHS and Sobol' fill the unit cube evenly, far better than random: the KS distance shrinks ~1/n
    # (LHS: at most 1/n by construction; Sobol' in 1-D: a (0, 1)-sequence, ≤ (log₂ n + 1)/n)
    if sampling != "random":
        bound = 1.01 / s.runs if sampling == "lhs" else (math.log2(s.runs) + 1) / s.runs
        assert stats.kstest(x["n"], cdfs["n"]).statistic < bound
    counts = np.array([(x["ch"] == v).mean() for v in (-0.01, 0.0, 0.02)])
    assert np.all(np.abs(counts - [0.2, 0.5, 0.3]) < 4 * np.sqrt(0.25 / s.runs))
    assert x["tn"].min() >= -25.5 * deg and x["tn"].max() <= -23 * deg


@pytest.mark.parametrize("sampling", ["random", "lhs", "sobol"])
def test_run_inputs_depend_on_seed_and_run_id_only(sampling: str) -> None:
    s = load(all_kinds(), sampling=sampling)
    whole = s.inputs(0, 200)
    pieces = np.vstack([s.inputs(a, b) for a, b in ((0, 7), (7, 8), (8, 150), (150, 200))])
    assert np.array_equal(whole, pieces)
    assert np.array_equal(s.inputs(123, 124)[0], whole[123])
    assert not np.array_equal(load(all_kinds(), seed=12, sampling=sampling).inputs(0, 5), whole[:5])
    s2 = pickle.loads(pickle.dumps(s))  # what a Dask worker receives
    assert np.array_equal(s2.inputs(40, 60), whole[40:60])


def test_lhs_puts_one_run_in_each_stratum_of_every_input() -> None:
    s = load(study("runs = 500", GAMMA + SPEED), sampling="lhs")
    u = s.uniforms(0, s.runs)
    for j in range(u.shape[1]):
        assert np.array_equal(np.sort(np.floor(u[:, j] * s.runs)), np.arange(s.runs))


def test_gaussian_copula_gives_the_bivariate_normal_rank_correlation() -> None:
    # Spearman's ρ_s of a bivariate normal with correlation ρ is (6/π) asin(ρ/2) (Pearson 1907); normal
    # marginals keep it, and ranks are invariant under the marginal transforms of any other distribution
    text = study("runs = 20000\nseed = 3\ncorrelation = { names = [\"sped\", \"gamma\"], "
                 "matrix = [[1, -0.6], [-0.6, 1]] }", GAMMA + SPEED)
    s = load(text)
    x = dict(zip(s.columns, s.inputs(0, s.runs).T))
    rho_s = stats.spearmanr(x["gamma"], x["sped"]).statistic
    exact = 6 / math.pi * math.asin(-0.6 / 2)
    assert abs(rho_s - exact) < 4 * 0.7 / math.sqrt(s.runs)  # ≈ 4σ of ρ_s's sampling error
    assert abs(stats.spearmanr(x["gamma"], x["alt"]).statistic) < 4 / math.sqrt(s.runs)
    assert stats.kstest(x["gamma"], stats.norm(-25 * math.pi / 180, 0.1 * math.pi / 180).cdf).pvalue > 1e-3


def test_cone_dispersion_spreads_the_nose_uniformly_over_the_cap() -> None:
    # the nose x_b turned by the rotation vector (0, θy, θz): its angle from the nominal nose is |θ|, and a
    # uniform direction on a cap of half-angle θmax has cos|θ| uniform on [cos θmax, 1] (Archimedes)
    s = load(study("runs = 4000", '[dispersion.a]\nkey = "attitude.rotation_error"\ndistribution = "cone"\n'
                                 'half_angle = "5 deg"\n'))
    v = s.inputs(0, s.runs)
    assert np.all(v[:, 0] == 0)
    tilt = np.hypot(v[:, 1], v[:, 2])
    c = math.cos(math.radians(5))
    assert stats.kstest(np.cos(tilt), stats.uniform(c, 1 - c).cdf).pvalue > 1e-3
    az = np.arctan2(v[:, 2], v[:, 1])
    assert stats.kstest(az, stats.uniform(-math.pi, 2 * math.pi).cdf).pvalue > 1e-3


def test_mean_defaults_to_the_nominal_and_the_hash_tracks_the_spec() -> None:
    s = load(study("runs = 10", GAMMA))
    d = s.dispersions[0]
    assert d.params["mean"] == pytest.approx(math.radians(-25), abs=1e-15)
    assert load(study("runs = 10", GAMMA)).spec_hash == s.spec_hash
    assert load(study("runs = 11", GAMMA)).spec_hash != s.spec_hash
    assert load(study("runs = 10", GAMMA.replace("0.1 deg", "0.2 deg"))).spec_hash != s.spec_hash


def test_attitude_dispersions_from_quatdyn_attitude_bingham_and_correlated_normal() -> None:
    from quatdyn import Rotation
    from quatdyn.attitude import Bingham

    # Bingham: concentrated, its rotation vectors have the tangent-normal covariance diag(σ²)
    sig = np.radians([1.0, 2.0, 0.5])
    text = study("runs = 3000", '[dispersion.a]\nkey = "attitude.rotation_error"\ndistribution = "bingham"\n'
                                'sigma = ["1 deg", "2 deg", "0.5 deg"]\n')
    v = load(text).inputs(0, 3000)
    np.testing.assert_allclose(np.sqrt(np.diag(np.cov(v.T))), sig, rtol=0.06)
    np.testing.assert_array_equal(v, load(text).inputs(0, 3000))  # each run's draw depends on its id only
    # wide: the maximum-likelihood Bingham of the sampled error quaternions has the concentrations asked for
    s = load(study("runs = 4000", '[dispersion.a]\nkey = "attitude.rotation_error"\ndistribution = "bingham"\n'
                                  'sigma = ["40 deg", "60 deg", "30 deg"]\n'))
    q = Rotation.from_rotvec(s.inputs(0, s.runs)).as_quat(scalar_first=True)
    fit = Bingham.fit(q)
    want = -2.0 / np.radians([40.0, 60.0, 30.0]) ** 2
    # the concentration of the fitted column closest to each body axis (rows 1–3 of M are x, y, z)
    got = [fit.z[int(np.argmax(np.abs(fit.m[k + 1])))] for k in range(3)]
    np.testing.assert_allclose(got, want, rtol=0.1)
    # a correlated tangent normal
    s = load(study("runs = 4000", '[dispersion.a]\nkey = "attitude.rotation_error"\ndistribution = "normal"\n'
                                  'sigma = "1 deg"\ncorrelation = [[1, 0.6, 0], [0.6, 1, -0.3], [0, -0.3, 1]]\n'))
    r = np.corrcoef(s.inputs(0, s.runs).T)
    np.testing.assert_allclose(r, [[1, 0.6, 0], [0.6, 1, -0.3], [0, -0.3, 1]], atol=0.05)


@pytest.mark.parametrize("extra, phrase", [
    ('distribution = "normal"\nsigma = "1 deg"\ncorrelation = [[1, 2, 0], [2, 1, 0], [0, 0, 1]]\n', "positive definite"),
    ('distribution = "normal"\nsigma = "1 deg"\ncorrelation = [[1, 0], [0, 1]]\n', "3×3"),
    ('distribution = "bingham"\n', "needs `sigma`"),
    ('distribution = "bingham"\nsigma = "1 deg"\nhalf_angle = "2 deg"\n', "half_angle not used"),
])
def test_bad_attitude_dispersions_are_refused(extra: str, phrase: str) -> None:
    from quatdyn.studies.montecarlo.spec import SpecError

    with pytest.raises(SpecError, match=phrase):
        load(study("runs = 10", '[dispersion.a]\nkey = "attitude.rotation_error"\n' + extra))


@given(seed=st.integers(0, 2**64 - 1), run=st.integers(0, 2**53 - 1), dim=st.integers(1, 40))
@settings(max_examples=300, deadline=None)
def test_native_run_uniforms_are_numpys_seed_sequence_and_pcg64(seed: int, run: int, dim: int) -> None:
    # numpy as the oracle: the generator a run of a "random" study used to build for itself
    want = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(0, run))).random(dim)
    got = _k.montecarlo_uniforms(seed, run, run + 1, dim)[0]
    assert got.tobytes() == want.tobytes()


def test_a_seed_beyond_64_bits_takes_numpys_own_generator() -> None:
    s = load(study("runs = 3", GAMMA), seed=2**64 + 5)
    u = s.uniforms(0, 3)
    want = [np.random.default_rng(np.random.SeedSequence(2**64 + 5, spawn_key=(0, i))).random(1) for i in range(3)]
    assert np.array_equal(u, np.clip(np.array(want), 1e-300, 1.0 - 2.0**-53))
