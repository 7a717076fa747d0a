"""One error model: every deliberate error is a QuatdynError (a ValueError) of the right class carrying its
attributes; a caught panic is an InternalError; the CLI prints one line and exits 2 (130 on Ctrl-C), and
``--debug`` shows the traceback instead."""

from __future__ import annotations

import ast
import pathlib

import numpy as np
import pytest

import quatdyn
from quatdyn import _quatdyn as _k
from quatdyn import dynamics, montecarlo
from quatdyn import reentry as rt
from quatdyn.cli import main

PACKAGE = pathlib.Path(quatdyn.__file__).parent


def test_one_family_of_value_errors() -> None:
    for cls in (quatdyn.ScenarioError, quatdyn.InputError, quatdyn.IntegrationError, quatdyn.ResultFileError,
                quatdyn.InternalError, montecarlo.SpecError, montecarlo.StudyError):
        assert issubclass(cls, quatdyn.QuatdynError) and issubclass(cls, ValueError)
    assert issubclass(montecarlo.SpecError, quatdyn.ScenarioError)


def test_no_bare_value_or_runtime_error_is_raised_in_the_package() -> None:
    # the guard that keeps the model whole: a new `raise ValueError(...)` would escape the family
    offenders = []
    for f in PACKAGE.glob("*.py"):
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Raise) and isinstance(node.exc, ast.Call) and isinstance(node.exc.func, ast.Name):
                if node.exc.func.id in ("ValueError", "RuntimeError", "Exception"):
                    offenders.append(f"{f.name}:{node.lineno}")
    assert not offenders, offenders


@pytest.mark.parametrize("text, key, line, column", [
    ('[entry]\nspeed = 7\n', "entry.speed", 2, 9),
    ('title = "t"\n[attitude]\nspin_rate = "2 m"\n', "attitude.spin_rate", 3, 13),
    ('[entry]\nsped = "7 m/s"\n', "entry.sped", 2, 1),
    ('[vehicle]\npreset = "wrhead"\n', "vehicle.preset", 2, 10),
    # found after parsing: the key's value, or its table's header when the key is missing
    ('[vehicle]\nmodel = "rigid"\n\n[stop]\ntime = "1 s"\n', "vehicle.mass", 1, 1),
    ('[aerodynamics]\nmodel = "coefficients"\nC_D = { mach = [0.5, 0.4], values = [1.0, 2.0] }\n',
     "aerodynamics.C_D.mach", 3, 16),
])
def test_scenario_error_names_key_line_and_column(text: str, key: str, line: int | None,
                                                   column: int | None) -> None:
    with pytest.raises(quatdyn.ScenarioError) as e:
        rt.Scenario(text)
    assert (e.value.key, e.value.line, e.value.column) == (key, line, column)


def test_scenario_error_fields_are_the_value_its_span_and_the_reason() -> None:
    with pytest.raises(quatdyn.ScenarioError) as e:
        rt.Scenario('[entry]\nspeed = "-7 km/s"\n')
    f = e.value
    assert (f.key, f.value, f.reason) == ("entry.speed", '"-7 km/s"', "must be positive")
    assert (f.line, f.column, f.end_line, f.end_column) == (2, 9, 2, 18)
    assert str(f) == "entry.speed: must be positive (line 2, column 9)"


def test_scenario_error_names_the_file(tmp_path: pathlib.Path) -> None:
    f = tmp_path / "s.toml"
    f.write_text('[entry]\nspeed = 7\n', encoding="utf-8")
    with pytest.raises(quatdyn.ScenarioError) as e:
        rt.Scenario.from_file(f)
    assert e.value.file == str(f) and str(e.value).startswith(f"{f}: ") and e.value.line == 2
    f.write_bytes(b"\xff\xfe[entry]")
    with pytest.raises(quatdyn.ScenarioError, match="not UTF-8"):
        rt.Scenario.from_file(f)


def test_input_error_names_the_argument_and_the_first_bad_item() -> None:
    q = np.tile([0.0, 0.0, 0.0, 1.0], (5, 1))
    q[3] = 0.0
    with pytest.raises(quatdyn.InputError) as e:
        quatdyn.Rotation.from_quat(q)
    assert (e.value.argument, e.value.index) == ("quat", 3)
    with pytest.raises(quatdyn.InputError):
        rt.run(case="nonsense")


def test_integration_error_says_where_it_stopped() -> None:
    with pytest.raises(quatdyn.IntegrationError) as e:
        dynamics.simulate_attitude(np.diag([1.0, 2.0, 3.0]), [1.0, 0.0, 0.0, 0.0], [0.1, 2.0, 0.1], (0.0, 100.0),
                                   max_steps=10)
    assert e.value.step == 10 and "max_steps" in e.value.reason


def test_result_file_error_names_the_path(tmp_path: pathlib.Path) -> None:
    f = tmp_path / "not.parquet"
    f.write_text("hello", encoding="utf-8")
    with pytest.raises(quatdyn.ResultFileError) as e:
        rt.read_result(f)
    assert e.value.path == str(f)


def test_a_caught_panic_is_an_internal_error() -> None:
    with pytest.raises(quatdyn.InternalError, match="please report"):
        _k._internal_panic_probe()


def test_cli_prints_one_line_and_exits_2(tmp_path: pathlib.Path, capsys) -> None:
    f = tmp_path / "bad.toml"
    f.write_text('[entry]\nspeed = 7\n', encoding="utf-8")
    assert main(["reentry", "--scenario", str(f), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f'quatdyn: error: {f}:2:9: entry.speed: 7 needs a unit: write it as a string, e.g. "7 m/s"']
    assert not (tmp_path / "o").exists()
    assert main(["reentry", "--scenario", str(tmp_path / "missing.toml")]) == 2
    assert capsys.readouterr().err.strip().count("\n") == 0
    with pytest.raises(quatdyn.ScenarioError):
        main(["--debug", "reentry", "--scenario", str(f)])
