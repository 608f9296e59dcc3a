"""TOML in and out: the only place that parses TOML text or writes it.

Syntax, encoding and file-system errors of an input file become a
:class:`~dvatool.io.problems.ConfigError` with one problem line.
"""

from __future__ import annotations

import tomllib
import typing
from pathlib import Path
from typing import Any

from dvatool.io.problems import ConfigError, Problem


def read_toml(path: str | Path) -> dict[str, Any]:
    """Parse a TOML file; syntax, encoding and file-system errors become a ConfigError."""
    path = Path(path)
    name = str(path)
    if path.is_dir():
        raise ConfigError(name, [Problem("", "is a folder, not a TOML file")])
    if path.exists() and not path.is_file():  # a FIFO or a device would block or never end
        raise ConfigError(name, [Problem("", "is not a regular file")])
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise ConfigError(name, [Problem("", "no such file")]) from None
    except OSError as exc:
        raise ConfigError(name, [Problem("", f"cannot be read ({exc.strerror})")]) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(
            name, [Problem("", f"is not UTF-8 text (bad byte at offset {exc.start})")]
        ) from None
    if not text.strip():
        raise ConfigError(name, [Problem("", "is empty")])
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        message = str(exc)
        line = getattr(exc, "lineno", None)
        col = getattr(exc, "colno", None)
        if line is None and "(at line " in message:
            message, _, where = message.rpartition(" (at line ")
            line_s, _, col_s = where.rstrip(")").partition(", column ")
            line, col = int(line_s), int(col_s)
        elif line is not None:
            message = getattr(exc, "msg", message)
        where = f"line {line}, column {col}" if line is not None else "?"
        raise ConfigError(name, [Problem(where, f"invalid TOML: {message}")]) from None


def toml_text(data: dict[str, Any], header: typing.Sequence[str] = ()) -> str:
    """A document as TOML text (tomli-w), after the ``# `` comment lines of ``header``."""
    import tomli_w

    comments = "".join(f"# {line}".rstrip() + "\n" for line in header)
    return comments + ("\n" if comments else "") + tomli_w.dumps(data)
