"""A study whose scenario is a TOML table of numbers: :class:`TableStudy`, whose numbers a dispersion sets by their
dotted keys."""

from __future__ import annotations

import datetime
import json
import tomllib
from abc import abstractmethod
from dataclasses import dataclass
from typing import Any, Callable, ClassVar, Sequence

import numpy as np

from quatdyn.errors import InputError, ScenarioError
from quatdyn.studies.framework.contract import StudyType, load_study
from quatdyn.studies.framework.results import F64, StudyResult


class TableStudy(StudyType):
    """A study whose scenario is a TOML table: every float, and every quantity string ("3 kg") of a key whose
    unit the study declares (:attr:`units`), is a number a dispersion may set, keyed by its dotted path. A
    subclass implements :meth:`configure` (the validated configuration of a table) and :meth:`execute` (a run
    of it); loading, resolving, listing and setting numbers come with it.

    >>> from quatdyn.studies.framework import Column
    >>> class Drop(TableStudy):
    ...     name = "drop"
    ...     columns = (Column("t", "s", "time"),)
    ...     def configure(self, table):
    ...         return float(table.get("height", 1.0))
    ...     def execute(self, config, case, progress):
    ...         return self.result({"t": np.array([0.0, (2 * config / 9.80665) ** 0.5])}, {}, "ground")
    >>> s = Drop().load("height = 4.9")
    >>> Drop().parameters(s)
    [('height', '', 4.9)]
    >>> round(float(Drop().run(s)["t"][-1]), 4)
    0.9997
    """

    #: the SI unit of each dotted key holding a quantity ("mass": "kg"); other strings are not numbers
    units: ClassVar[dict[str, str]] = {}
    #: the table a scenario's own entries are laid over: every default, so that the resolved scenario and the
    #: numbers a dispersion may set include them
    defaults: ClassVar[dict[str, Any]] = {}

    @abstractmethod
    def configure(self, table: dict[str, Any]) -> Any:
        """The study's configuration of a table (a :class:`quatdyn.ScenarioError` naming what is wrong).

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> st.configure({"body": {"ixx": "1 kg*m^2", "iyy": "2 kg*m^2", "izz": "2.5 kg*m^2"}}).inertia
        (1.0, 2.0, 2.5)
        """

    @abstractmethod
    def execute(self, config: Any, case: str | None, progress: Callable[[float, str], Any] | None) -> StudyResult:
        """One run of a configuration.

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> st.execute(st.load("").config, None, None).stopped_by
        'flipped'
        """

    def load(self, text: str) -> "TableScenario":
        """The scenario of ``text``: the study's :attr:`defaults` with the file's table laid over them (the Monte Carlo tables apart), and its configuration.

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> st.load('[spin]\\nx = "0.02 rad/s"').table["spin"]
        {'x': '0.02 rad/s', 'y': '2 rad/s', 'z': '0 rad/s'}
        """
        try:
            table = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            raise ScenarioError(str(e), reason=str(e)) from None
        body = _merged(self.defaults, {k: v for k, v in table.items() if k not in ("montecarlo", "dispersion")})
        return TableScenario(text, body, self.configure(body), self.spec)

    def resolved(self, scenario: Any, case: str | None = None) -> str:
        """The table with every default, as TOML.

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> st.resolved(st.load("")).splitlines()[:2]
        ['[body]', 'ixx = "1 kg*m^2"']
        """
        return _toml(scenario.table)

    def run(self, scenario: Any, case: str | None = None,
            progress: Callable[[float, str], Any] | None = None) -> StudyResult:
        """One run of the scenario's configuration (:meth:`execute`), its result carrying the resolved scenario.

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> "[body]" in st.run(st.load("")).scenario
        True
        """
        res = self.execute(scenario.config, case, progress)
        if not res.scenario:
            res.scenario = self.resolved(scenario)
        return res

    def result(self, columns: dict[str, F64], summary: dict[str, tuple[float, str]], stopped_by: str,
               case: str | None = None, scenario: str = "") -> StudyResult:
        """A :class:`StudyResult` of this study from its columns (in :attr:`columns`' units) and summary
        (name: (value, unit)).

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> r = st.result({"t": [0.0, 1.0]}, {"flip_time": (0.5, "s")}, "time")
        >>> r.units["t"], r.summary_units["flip_time"], r.case
        ('s', 's', 'tumbling')
        """
        meta = {c.name: c for c in self.columns}
        return StudyResult(self.name, case or self.name, {n: np.ascontiguousarray(v, dtype=np.float64)
                                                           for n, v in columns.items()},
                           {n: meta[n].unit for n in columns}, {n: meta[n].description for n in columns},
                           {k: float(v) for k, (v, _) in summary.items()}, {k: u for k, (_, u) in summary.items()},
                           scenario, stopped_by,
                           {"quatdyn.created": datetime.datetime.now(datetime.timezone.utc).isoformat(
                               timespec="seconds")}, dict(self.conventions))

    def tables(self, scenario: Any) -> tuple[dict[str, Any], dict[str, Any]]:
        """The file's ``[montecarlo]`` and ``[dispersion]`` tables.

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> sorted(st.tables(st.load(open("examples/toy_study/tumbling.toml").read()))[1])
        ['iyy', 'wobble']
        """
        doc = tomllib.loads(scenario.text)
        return dict(doc.get("montecarlo", {})), dict(doc.get("dispersion", {}))

    def _numbers(self, table: dict[str, Any], prefix: str = "") -> list[tuple[str, str, float]]:
        from quatdyn import _quatdyn as _k

        out = []
        for k, v in table.items():
            key = f"{prefix}{k}"
            if isinstance(v, dict):
                out += self._numbers(v, key + ".")
            elif isinstance(v, float):
                out.append((key, "", v))
            elif isinstance(v, str) and key in self.units:
                out.append((key, self.units[key], float(_k.parse_quantity_si(v, self.units[key]))))
        return out

    def parameters(self, scenario: Any) -> list[tuple[str, str, float]]:
        """Every float of the table, and every quantity of a key in :attr:`units` in SI, sorted by key.

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> st.parameters(st.load(""))[0]
        ('body.ixx', 'kg*m^2', 1.0)
        """
        return sorted(self._numbers(scenario.table))

    def apply(self, scenario: Any, setters: Sequence[int], values: Sequence[float]) -> "TableScenario":
        """A copy with ``values`` at ``setters`` (a quantity written in SI with its SI unit), configured again.

        >>> st = load_study("examples/toy_study/tumbling.py:STUDY")
        >>> s = st.load("")
        >>> st.apply(s, st.setters(s, ["body.ixx"]), [1.5]).table["body"]["ixx"]
        '1.5 kg*m^2'
        """
        params = self.parameters(scenario)
        table = json.loads(json.dumps(scenario.table))
        for s, v in zip(setters, values):
            key, unit, _ = params[s]
            *head, last = key.split(".")
            t = table
            for h in head:
                t = t[h]
            # a quantity is set in SI, written with its SI unit
            t[last] = f"{float(v)!r} {unit}" if unit else float(v)
        return TableScenario(_toml(table), table, self.configure(table), self.spec)


def _merged(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    """``over`` laid over ``base``, table by table."""
    out = json.loads(json.dumps(base))
    for k, v in over.items():
        out[k] = _merged(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


@dataclass(frozen=True)
class TableScenario:
    """A :class:`TableStudy`'s scenario: its text, the table (without the Monte Carlo tables), the configuration
    the study made of it, and the study's import spec. It pickles as (spec, text), read again where it lands (a
    Dask worker imports the study first)."""

    text: str
    table: dict[str, Any]
    config: Any
    study: str = ""

    def __reduce__(self) -> tuple[Any, tuple[str, str]]:
        return (_table_scenario, (self.study, self.text))


def _table_scenario(study: str, text: str) -> Any:
    return load_study(study).load(text)


def _toml(table: dict[str, Any], prefix: str = "") -> str:
    """A table of numbers, strings, booleans, lists and sub-tables as TOML text."""
    def value(v: Any) -> str:
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, (int, float)):
            return repr(v)
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, list):
            return "[" + ", ".join(value(x) for x in v) + "]"
        raise InputError(f"cannot write {v!r} as TOML")

    lines = [f"{k} = {value(v)}" for k, v in table.items() if not isinstance(v, dict)]
    out = "\n".join(lines) + ("\n" if lines else "")
    for k, v in table.items():
        if isinstance(v, dict):
            out += ("\n" if out else "") + f"[{prefix}{k}]\n" + _toml(v, f"{prefix}{k}.")
    return out
