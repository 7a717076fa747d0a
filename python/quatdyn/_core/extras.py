"""Dependencies by use: ``pip install quatdyn`` needs numpy only (the scipy drop-in, dynamics, frames, filters, the
re-entry engine with CSV output); the rest sits behind extras (pyproject.toml), and a missing one is named in a
one-line error. Wrap each lazy import of an optional package in ``with needs("extra", "what needs it"):``."""

from __future__ import annotations

import contextlib
from typing import Iterator

from quatdyn.errors import MissingExtraError

@contextlib.contextmanager
def needs(extra: str | None, what: str) -> Iterator[None]:
    """Turns a missing package imported inside the block into a one-line :class:`MissingExtraError` naming the
    extra that provides it (``None``: the package itself, as for scipy interoperability)."""
    try:
        yield
    except ModuleNotFoundError as e:
        top = (e.name or "").split(".")[0]
        if not top or top == "quatdyn":
            raise
        how = f"pip install 'quatdyn[{extra}]'" if extra else f"pip install {top}"
        raise MissingExtraError(f"{what} needs {top}: {how}", extra=extra or top, module=top) from None
