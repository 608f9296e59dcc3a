"""Problems in input files: one line each, naming the file, the key path and what was expected.

A :class:`Problem` names the key path (``wheelset.shafts[2].diameter``; array indices count from
0), the bad value and what was expected; a :class:`ConfigError` carries every problem of one
file, so all of them are reported before anything is computed.
"""

from __future__ import annotations

import difflib
import json
import math
import types
import typing
from dataclasses import dataclass, field
from typing import Annotated, Any

from pydantic import BaseModel, ValidationError


@dataclass(frozen=True)
class Problem:
    """One problem in an input file: where (key path) and what."""

    path: str
    message: str

    def render(self, file: str) -> str:
        where = f"{file}: {self.path}: " if self.path else f"{file}: "
        return f"{where}{self.message}"


class DvatoolWarning(UserWarning):
    """A warning about an input (an implausible value, a likely unit slip) from the Python API.

    The command line prints the same lines on stderr (``warning: ...``) and ``--strict`` makes
    them errors; in Python, ``warnings.simplefilter("error", DvatoolWarning)`` does.
    """


@dataclass
class ConfigError(Exception):
    """Bad input: one or more problems in one file (exit code 2)."""

    file: str
    problems: list[Problem] = field(default_factory=list)

    def lines(self) -> list[str]:
        return [p.render(self.file) for p in self.problems]

    def __str__(self) -> str:
        return "\n".join(self.lines())


def show_value(value: Any) -> str:
    """A value as the user wrote it in TOML (true, "text", 1.5)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)  # quoted, newlines escaped: one line
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, int) and abs(value) >= 10**15:
        return f"{value:.3g}"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, list):
        return "an array"
    return str(value)


def key_path(loc: tuple[Any, ...]) -> str:
    """A pydantic location as a key path: ``("shafts", 2, "bore")`` -> ``shafts[2].bore``."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def did_you_mean(word: str, choices: typing.Iterable[str]) -> str:
    """A `` (did you mean 'x'?)`` hint naming the closest of ``choices``, or nothing."""
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


# --------------------------------------------------------------------------------------------
# Pydantic errors -> Problems
# --------------------------------------------------------------------------------------------


def _unwrap(annotation: Any) -> Any:
    """The model class behind Optional[...] / list[...] / dict[str, ...] / Annotated[...]."""
    while True:
        origin = typing.get_origin(annotation)
        if origin is Annotated:
            annotation = typing.get_args(annotation)[0]
        elif origin in (typing.Union, types.UnionType):
            args = [a for a in typing.get_args(annotation) if a is not type(None)]
            annotation = args[0]
        else:
            return annotation


def _model_at(root: type[BaseModel], loc: tuple[Any, ...]) -> type[BaseModel] | None:
    current: Any = root
    for part in loc:
        current = _unwrap(current)
        if isinstance(part, int):
            if typing.get_origin(current) in (list, tuple):
                current = typing.get_args(current)[0]
            continue
        if isinstance(current, type) and issubclass(current, BaseModel):
            if part not in current.model_fields:
                return None
            current = current.model_fields[part].annotation
        elif typing.get_origin(current) is dict:
            current = typing.get_args(current)[1]
        else:
            return None
    current = _unwrap(current)
    return current if isinstance(current, type) and issubclass(current, BaseModel) else None


def problems_from_validation(error: ValidationError, root: type[BaseModel]) -> list[Problem]:
    """Translate a pydantic ``ValidationError`` into one :class:`Problem` per error.

    ``root`` is the model that was validated (``Config``, ``MaterialsFile``): an unknown key's
    "did you mean" hint comes from the fields of the table that holds it.
    """
    out: list[Problem] = []
    for err in error.errors(include_url=False):
        loc = tuple(err["loc"])
        kind = err["type"]
        value = err.get("input")
        if kind == "extra_forbidden":
            parent = _model_at(root, loc[:-1])
            hint = did_you_mean(str(loc[-1]), parent.model_fields) if parent else ""
            message = f"unknown key{hint}"
        elif kind == "missing":
            message = "missing required key"
        elif kind == "literal_error":
            expected = err.get("ctx", {}).get("expected", "")
            message = f"expected one of {expected} (got {show_value(value)})"
        elif kind in ("model_type", "model_attributes_type", "dict_type"):
            message = f"expected a table (got {show_value(value)})"
        elif kind in ("list_type", "tuple_type"):
            message = f"expected an array (got {show_value(value)})"
        elif kind in ("too_short", "too_long"):
            message = f"{err['msg'].lower()} (got {show_value(value)})"
        elif kind.startswith("dva_"):
            message = err["msg"]
            index = (err.get("ctx") or {}).get("index")
            if index is not None:  # an element of an array checked by io.fields.element
                loc = (*loc, int(index))
        else:
            message = f"{err['msg']} (got {show_value(value)})"
        out.append(Problem(key_path(loc), message))
    return out
