"""quatdyn's exceptions: one family, every one a ``ValueError`` (so code written for scipy's errors keeps working).

- :class:`QuatdynError`: the base; catch it to catch everything quatdyn refuses.
- :class:`ScenarioError`: a scenario or study file (TOML) is invalid: ``key``, ``line``, ``column``, ``file`` when
  known.
- :class:`InputError`: a function argument is invalid: ``argument`` and, for arrays, the first bad ``index``.
- :class:`IntegrationError`: an integration could not finish: ``t`` (s), ``step``, ``reason``.
- :class:`ResultFileError`: a result file or study directory cannot be read (``path``).
- :class:`InternalError`: a bug caught at the Rust boundary (a panic); please report it.

Wrong *types* (a str where an array is expected) stay ``TypeError``, as in numpy and scipy. docs/errors.md lists
the classes, the CLI's exit codes and what is left on disk when a run fails or is interrupted.

>>> import quatdyn
>>> try:
...     quatdyn.Rotation.from_quat([0.0, 0.0, 0.0, 0.0])
... except quatdyn.InputError as e:
...     print(type(e).__name__, isinstance(e, ValueError), e.argument, e.index)
InputError True quat 0
"""

from __future__ import annotations

import re

__all__ = ["InputError", "IntegrationError", "InternalError", "MissingExtraError", "QuatdynError", "ResultFileError",
           "ScenarioError", "ZeroNormError", "ZeroWeightsError"]


class QuatdynError(ValueError):
    """Base of every error quatdyn raises on purpose.

    Examples
    --------
    >>> import quatdyn
    >>> try:
    ...     quatdyn.Rotation.from_quat([0.0, 0.0, 0.0, 0.0])
    ... except quatdyn.QuatdynError as e:           # catches every refusal, and is a ValueError
    ...     print(type(e).__name__, isinstance(e, ValueError))
    InputError True
    """


class ScenarioError(QuatdynError):
    """An invalid scenario, with where and why as fields (as pydantic-core's line errors): ``key`` (the dotted key
    path), ``line``, ``column``, ``end_line``, ``end_column`` (1-based, the span of the value or of the table
    missing a key), ``value`` (as the file writes it), ``reason`` (what is wrong, without where) and ``file``.

    Examples
    --------
    >>> import quatdyn
    >>> from quatdyn.flight import Scenario
    >>> try:
    ...     Scenario('[entry]\\nspeed = "fast"')
    ... except quatdyn.ScenarioError as e:
    ...     print(e.key, e.line, e.column, e.value)
    entry.speed 2 9 "fast"
    """

    def __init__(self, message: str, *, key: str | None = None, line: int | None = None, column: int | None = None,
                 file: str | None = None, reason: str | None = None, value: str | None = None,
                 end_line: int | None = None, end_column: int | None = None) -> None:
        #: What is wrong, without where; the command line prints it once after FILE:LINE:COLUMN and the key.
        self.reason = reason if reason is not None else message
        self.key, self.line, self.column, self.file, self.value = key, line, column, file, value
        self.end_line, self.end_column = end_line, end_column
        super().__init__(f"{file}: {message}" if file else message)

    def in_file(self, file: str) -> "ScenarioError":
        """This error, said of ``file`` (same fields; the class kept, as for a Monte Carlo :class:`SpecError`)."""
        e = type(self).__new__(type(self))
        ScenarioError.__init__(e, str(self), key=self.key, line=self.line, column=self.column, file=file,
                               reason=self.reason, value=self.value, end_line=self.end_line,
                               end_column=self.end_column)
        return e


class InputError(QuatdynError):
    """An invalid argument: ``argument`` (its name, when known) and ``index`` (the first bad item of an array).

    Examples
    --------
    >>> import quatdyn
    >>> try:
    ...     quatdyn.Rotation.from_quat([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]])
    ... except quatdyn.InputError as e:
    ...     print(e.argument, e.index)
    quat 1
    """

    def __init__(self, message: str, *, argument: str | None = None, index: int | None = None) -> None:
        if argument is None:
            a = re.search(r"`([A-Za-z_]\w*)`", message)
            argument = a.group(1) if a else None
        if index is None:
            i = re.search(r"(?:index|item) (\d+)", message)
            index = int(i.group(1)) if i else None
        self.argument, self.index = argument, index
        super().__init__(message)


class IntegrationError(QuatdynError):
    """An integration stopped short: ``t`` (s) where it stopped, ``step`` count, ``reason`` in words.

    Examples
    --------
    >>> import quatdyn
    >>> import quatdyn.dynamics as dyn
    >>> try:
    ...     dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.0, 0.0, 1.0], (0.0, 10.0), max_steps=3)
    ... except quatdyn.IntegrationError as e:
    ...     print(e.step, "-", e.reason)
    3 - more than max_steps = 3 steps needed
    """

    def __init__(self, message: str, *, t: float | None = None, step: int | None = None,
                 reason: str | None = None) -> None:
        self.t, self.step, self.reason = t, None if step is None else int(step), reason or message
        super().__init__(message)


class ResultFileError(QuatdynError):
    """A result file or study directory that cannot be read as one (``path``).

    Examples
    --------
    >>> import quatdyn
    >>> import quatdyn.reentry as reentry
    >>> try:
    ...     reentry.read_result("no-such-run.parquet")
    ... except quatdyn.ResultFileError as e:
    ...     print(e.path)
    no-such-run.parquet
    """

    def __init__(self, message: str, *, path: str | None = None) -> None:
        self.path = path
        super().__init__(message)


class InternalError(QuatdynError):
    """A bug: a panic caught at the Rust boundary (the message says where). Please report it.

    Examples
    --------
    >>> import quatdyn
    >>> issubclass(quatdyn.InternalError, quatdyn.QuatdynError)   # what a caught Rust panic becomes
    True
    """


class MissingExtraError(ImportError, QuatdynError):
    """A feature needs a package that sits behind an extra: ``pip install 'quatdyn[extra]'`` (``extra`` names
    it; for scipy interoperability it is the package itself). Also an ImportError, so ``except ImportError`` keeps
    working.

    Examples
    --------
    >>> import quatdyn
    >>> err = quatdyn.MissingExtraError("plots need matplotlib: pip install 'quatdyn[plot]'", extra="plot")
    >>> err.extra, isinstance(err, ImportError)
    ('plot', True)
    """

    def __init__(self, message: str, *, extra: str, module: str | None = None) -> None:
        super().__init__(message, name=module)
        self.extra = extra


class ZeroNormError(InputError, ZeroDivisionError):
    """Division by a zero quaternion (its inverse, a quotient): an :class:`InputError` that is also the
    ``ZeroDivisionError`` Python raises for ``1 / 0``.

    Examples
    --------
    >>> import quatdyn
    >>> try:
    ...     quatdyn.Quaternion([0.0, 0.0, 0.0, 0.0]).inverse()
    ... except ZeroDivisionError as e:                 # also a quatdyn.InputError
    ...     print(type(e).__name__, e)
    ZeroNormError inverse of a zero quaternion
    """


class ZeroWeightsError(InputError, ZeroDivisionError):
    """The weights of a mean sum to zero (over the axes averaged), so it cannot be normalized: an
    :class:`InputError` that is also the ``ZeroDivisionError`` scipy's ``RigidTransform.mean`` raises.
    ``Rotation.mean`` and ``RigidTransform.mean`` raise it alike.

    Examples
    --------
    >>> import quatdyn
    >>> r = quatdyn.Rotation.from_rotvec([[0.1, 0.0, 0.0], [0.0, 0.2, 0.0]])
    >>> try:
    ...     r.mean(weights=[0.0, 0.0])
    ... except ZeroDivisionError as e:                 # also a quatdyn.InputError
    ...     print(type(e).__name__, e)
    ZeroWeightsError `weights` sum to zero, can't be normalized.
    """
