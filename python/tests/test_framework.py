"""The study framework (quatdyn.studies.framework, docs/architecture.md): the toy study of examples/toy_study
against the physics it claims (the tennis-racket flip's asymptotic time, energy conservation), run through the
command line, Monte Carlo and the views with no change to the framework; a TableStudy's numbers set exactly; a
result read back by the study that wrote it; the skeleton of docs/architecture.md as written."""

from __future__ import annotations

import math
import pathlib
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quatdyn import ScenarioError
from quatdyn import montecarlo as mc
from quatdyn.cli import main
from quatdyn.errors import InputError
from quatdyn.studies import framework

ROOT = pathlib.Path(__file__).resolve().parents[2]
TOY = ROOT / "examples" / "toy_study"
SPEC = f"{TOY / 'tumbling.py'}:STUDY"
SCENARIO = (TOY / "tumbling.toml").read_text(encoding="utf-8")


def toy(**rates: str) -> str:
    text = SCENARIO
    for k, v in rates.items():
        text = re.sub(rf'^{k} = "[^"]*"', f'{k} = "{v}"', text, count=1, flags=re.M)
    return text


@pytest.mark.parametrize("eps", [1e-3, 1e-4])
def test_the_toy_flips_when_the_linear_growth_says(eps: float) -> None:
    # about the intermediate axis ω₁ = ε cosh λt, λ² = ω₂²(I₂ − I₁)(I₃ − I₂)/(I₁I₃), until the motion follows the
    # separatrix (the tanh/sech limit of Landau & Lifshitz's elliptic solution, Mechanics §37): ω₂ = Ω tanh λ(t − t₀),
    # ω₁ = c₁Ω sech λ(t − t₀), c₁² = I₂(I₃ − I₂)/(I₁(I₃ − I₁)); matching the tails, the body y axis passes 90° from
    # H at t₀ = ln(4c₁Ω/ε)/λ (derived in the test, its error O(ε²))
    study = framework.load_study(SPEC)
    res = study.run(study.load(toy(x=f"{eps} rad/s", duration="30 s")))
    i1, i2, i3, w2 = 1.0, 2.0, 2.5, 2.0
    lam = w2 * math.sqrt((i2 - i1) * (i3 - i2) / (i1 * i3))
    c1 = math.sqrt(i2 * (i3 - i2) / (i1 * (i3 - i1)))
    t_flip = math.log(4.0 * c1 * w2 / eps) / lam
    assert res.summary["flip_time"] == pytest.approx(t_flip, abs=0.02)  # s: the 0.01 s sample step, and O(ε²)
    assert res.summary["energy_drift"] < 1e-8
    assert res.stopped_by == "flipped" and res.units["omega_y"] == "rad/s"


def test_a_bad_toy_scenario_names_its_key() -> None:
    study = framework.load_study(SPEC)
    with pytest.raises(ScenarioError) as e:
        study.load(toy(izz="3.5 kg*m^2"))
    assert e.value.key == "body.izz" and "triangle inequality" in str(e.value)
    with pytest.raises(ScenarioError) as e:
        study.load(toy(iyy="2 m"))
    assert e.value.key == "body.iyy" and "length" in str(e.value)


def test_the_toy_runs_through_the_command_line_and_its_views(tmp_path: pathlib.Path, capsys) -> None:
    f = tmp_path / "tumbling.toml"
    f.write_text(SCENARIO, encoding="utf-8")
    assert main(["run", str(f), "--study", SPEC, "--show-scenario"]) == 0
    shown = capsys.readouterr().out
    assert '[body]' in shown and "montecarlo" not in shown
    out = tmp_path / "run"
    assert main(["run", str(f), "--study", SPEC, "--out", str(out), "--report"]) == 0
    names = sorted(p.name for p in out.iterdir())
    assert {"tumbling.parquet", "tumbling.csv", "tumbling.scenario.toml", "report.html", "omega_y.png"} <= set(names)
    back = framework.read_result(out / "tumbling.parquet", SPEC)
    assert back.study == "tumbling" and back.descriptions["omega_y"].startswith("body rate")
    assert main(["view", str(out / "tumbling.parquet"), "--study", SPEC, "--out", str(tmp_path / "v")]) == 0
    assert (tmp_path / "v" / "report.html").stat().st_size > 1e5
    # a second run refuses to overwrite without --force, in one line
    capsys.readouterr()
    assert main(["run", str(f), "--study", SPEC, "--out", str(out)]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_the_toy_runs_a_monte_carlo_study_on_dask(tmp_path: pathlib.Path, dask_client) -> None:
    res = mc.run(SCENARIO, runs=12, chunk=4, out=tmp_path / "mc", client=dask_client, study_type=SPEC)
    assert res.manifest["study"] == SPEC and res.n_failed == 0
    assert res.figures == ["flip_time", "peak_omega_x", "energy_drift"] and res.inputs == ["wobble", "iyy"]
    t = res.column("flip_time")
    # a larger initial wobble flips sooner: the rank correlation is strongly negative
    assert res.summary()["sensitivity"]["flip_time"]["wobble"] < -0.8
    assert np.all(np.isfinite(t)) and 4.0 < t.mean() < 10.0
    entry, figures, same = mc.rerun(tmp_path / "mc", 7)
    assert same is True and entry.study == "tumbling" and figures["flip_time"] == t[7]
    from quatdyn.studies.montecarlo.report import write_report

    written = write_report(res, tmp_path / "mc")
    assert written[-1].name == "report.html" and not any(p.name == "footprint.png" for p in written)


@given(value=st.floats(0.5, 40.0, allow_nan=False), key=st.sampled_from(["spin.y", "body.iyy", "run.duration"]))
@settings(max_examples=40, deadline=None)
def test_a_table_study_sets_its_numbers_exactly(value: float, key: str) -> None:
    study = framework.load_study(SPEC)
    s = study.load(SCENARIO)
    params = study.parameters(s)
    keys = [p[0] for p in params]
    if key == "body.iyy":
        value = 1.5 + value / 40.5  # inside 1.5 <= I_yy < I_zz = 2.5: the triangle inequality and the order
    c = study.apply(s, study.setters(s, [key]), [value])
    got = dict((k, v) for k, _, v in study.parameters(c))
    assert got[key] == value and all(got[k] == v for k, _, v in params if k != key)
    assert keys == [p[0] for p in study.parameters(c)]


def test_results_are_read_back_by_the_study_that_wrote_them(tmp_path: pathlib.Path) -> None:
    from quatdyn import reentry as rt

    path = rt.run(case="empty").to_parquet(tmp_path / "e.parquet")
    back = framework.read_result(path)
    assert type(back).__name__ == "FlightResult" and back.study == "flight"


def test_a_study_spec_that_is_not_a_study_is_refused(tmp_path: pathlib.Path) -> None:
    with pytest.raises(InputError, match="no such study file"):
        framework.load_study(f"{tmp_path / 'none.py'}:STUDY")
    f = tmp_path / "other.py"
    f.write_text("STUDY = 3\n", encoding="utf-8")
    with pytest.raises(InputError, match="is not a study"):
        framework.load_study(f"{f}:STUDY")
    with pytest.raises(InputError, match="no study named 'nosuch'"):
        framework.get("nosuch")


def test_the_skeleton_in_docs_architecture_runs_as_written(tmp_path: pathlib.Path) -> None:
    text = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")
    code = re.search(r"```python\n(.*?)```", text, re.S)
    assert code is not None
    f = tmp_path / "drop_study.py"
    f.write_text(code.group(1), encoding="utf-8")
    study = framework.load_study(f"{f}:STUDY")
    res = study.run(study.load('[stone]\nheight = "4.903325 m"\n'))
    assert res.summary["fall_time"] == pytest.approx(1.0, rel=1e-12)  # h = g t²/2 with h = g/2
    assert res["h"][-1] == pytest.approx(0.0, abs=1e-12)
