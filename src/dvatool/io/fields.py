"""Field types shared by every schema section, the base class of every table, and the walk
that collects every numeric field's :class:`~dvatool.units.Quantity`.

Each annotated type (:data:`Positive`, :data:`DampingRatio`, ...) checks a TOML value before
pydantic sees it, so a bad value gives one problem line in our words (``must be > 0 (got
-1.0)``), never pydantic's. The ``as_*`` functions are those checks, for section-specific
types built on them.

A numeric field declares its dimension and plausible range once, on the field
(``Annotated[Positive, Quantity(LENGTH, ...)]``, docs/architecture.md "Field metadata");
:func:`field_quantities` walks a schema and gives every numeric key pattern its quantity.
Key patterns: ``a.b`` nested tables, ``a[]`` every element of an array (of tables or of
numbers), ``a.*`` every value of a table with free keys (``shape = { wheel_left = 1.0 }``).
"""

import enum
import math
import types
import typing
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import cache, cached_property
from pathlib import Path
from typing import Annotated, Any, Generic, Literal, TypeVar

from pydantic import BaseModel, BeforeValidator, ConfigDict
from pydantic_core import PydanticCustomError

from dvatool.io.problems import Problem, show_value
from dvatool.units import Quantity


def as_number(value: Any) -> float:
    """A finite number (a TOML integer or float, never a boolean)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise PydanticCustomError(
            "dva_number", "expected a number (got {value})", {"value": show_value(value)}
        )
    value = float(value)
    if not math.isfinite(value):
        raise PydanticCustomError(
            "dva_finite", "must be a finite number (got {value})", {"value": show_value(value)}
        )
    return value


def element(index: int, check: Any, value: Any) -> Any:
    """``check(value)`` for element ``index`` of an array: its error carries the index, which
    :func:`dvatool.io.problems.problems_from_validation` adds to the key path (``a.b[0]``)."""
    try:
        return check(value)
    except PydanticCustomError as exc:
        raise PydanticCustomError(
            exc.type, exc.message_template, {**(exc.context or {}), "index": index}
        ) from None


def as_positive(value: Any) -> float:
    """A number > 0."""
    value = as_number(value)
    if value <= 0.0:
        raise PydanticCustomError(
            "dva_positive", "must be > 0 (got {value})", {"value": show_value(value)}
        )
    return value


def as_non_negative(value: Any) -> float:
    """A number >= 0."""
    value = as_number(value)
    if value < 0.0:
        raise PydanticCustomError(
            "dva_non_negative", "must be >= 0 (got {value})", {"value": show_value(value)}
        )
    return value


def as_damping_ratio(value: Any) -> float:
    """A damping ratio in [0, 1); one of 1 to 20 is refused with the hint that it looks like
    a percentage, as :mod:`dvatool.plausibility` hints it for 0.2 to 1 (its ``PERCENT`` slip
    into the plausible 0-0.2)."""
    value = as_number(value)
    if not 0.0 <= value < 1.0:
        percent = 1.0 <= value <= 20.0
        raise PydanticCustomError(
            "dva_damping",
            "must be a damping ratio in [0, 1) (got {value})" + (_SLIP if percent else ""),
            {"value": show_value(value), "si": f"{value / 100:.4g}"},
        )
    return value


_SLIP = ": is this in % ({si})?"  # the words of dvatool.plausibility.check_value


def as_whole(value: Any) -> int:
    """A whole number (``3`` or ``3.0``, never a boolean)."""
    if isinstance(value, float) and value.is_integer():
        value = int(value)
    if isinstance(value, bool) or not isinstance(value, int):
        raise PydanticCustomError(
            "dva_int", "expected a whole number (got {value})", {"value": show_value(value)}
        )
    return value


def as_text(value: Any) -> str:
    """A string."""
    if not isinstance(value, str):
        raise PydanticCustomError(
            "dva_str", "expected a string (got {value})", {"value": show_value(value)}
        )
    return value


def as_positive_int(value: Any) -> int:
    """A whole number >= 1."""
    value = as_whole(value)
    if value < 1:
        raise PydanticCustomError("dva_positive", "must be >= 1 (got {value})", {"value": value})
    return value


def as_boolean(value: Any) -> bool:
    """``true`` or ``false`` (never 0 or 1)."""
    if not isinstance(value, bool):
        raise PydanticCustomError(
            "dva_bool", "expected true or false (got {value})", {"value": show_value(value)}
        )
    return value


def as_fraction(value: Any) -> float:
    """A number in [0, 1]."""
    value = as_number(value)
    if not 0.0 <= value <= 1.0:
        raise PydanticCustomError(
            "dva_fraction",
            "must be a fraction in [0, 1] (got {value})",
            {"value": show_value(value)},
        )
    return value


MAX_ELEMENTS = 1000  # per shaft: the dense eigenproblem grows as (elements)^3


def as_element_count(value: Any) -> int:
    """Finite elements per shaft: 1 to :data:`MAX_ELEMENTS`."""
    value = as_positive_int(value)
    if value > MAX_ELEMENTS:
        raise PydanticCustomError(
            "dva_elements",
            "must be <= {limit} (got {value}); 10 per shaft are converged to < 0.1 %",
            {"value": show_value(value), "limit": MAX_ELEMENTS},
        )
    return value


@dataclass(frozen=True)
class JsonBounds:
    """The bounds of a field type in its JSON Schema (``dvatool schema``); the check itself is
    the type's ``as_*`` function."""

    bounds: tuple[tuple[str, float], ...]

    def __get_pydantic_json_schema__(self, core_schema: Any, handler: Any) -> dict[str, Any]:
        schema = dict(handler(core_schema))
        schema.update(self.bounds)
        return schema


def _bounds(**bounds: float) -> JsonBounds:
    return JsonBounds(tuple(bounds.items()))


Number = Annotated[float, BeforeValidator(as_number)]
ElementCount = Annotated[
    int, BeforeValidator(as_element_count), _bounds(minimum=1, maximum=MAX_ELEMENTS)
]
Positive = Annotated[float, BeforeValidator(as_positive), _bounds(exclusiveMinimum=0)]
NonNegative = Annotated[float, BeforeValidator(as_non_negative), _bounds(minimum=0)]
DampingRatio = Annotated[
    float, BeforeValidator(as_damping_ratio), _bounds(minimum=0, exclusiveMaximum=1)
]
Whole = Annotated[int, BeforeValidator(as_whole)]
PositiveInt = Annotated[int, BeforeValidator(as_positive_int), _bounds(minimum=1)]
Text = Annotated[str, BeforeValidator(as_text)]
Boolean = Annotated[bool, BeforeValidator(as_boolean)]
Fraction = Annotated[float, BeforeValidator(as_fraction), _bounds(minimum=0, maximum=1)]


class Section(BaseModel):
    """Base of every table in the file: unknown keys are errors."""

    model_config = ConfigDict(extra="forbid", frozen=True, defer_build=True)


def range_problems(path: str, pair: tuple[float, float] | None, what: str) -> list[Problem]:
    """A problem if the pair ``[low, high]`` at ``path`` is given and not low < high."""
    if pair is not None and not pair[0] < pair[1]:
        return [
            Problem(
                path,
                f"{what} must be [low, high] with low < high "
                f"(got [{show_value(pair[0])}, {show_value(pair[1])}])",
            )
        ]
    return []


# --------------------------------------------------------------------------------------------
# Key patterns and the quantity of every numeric field
# --------------------------------------------------------------------------------------------

ITEM = "[]"  # one segment: any element of an array
ANY = "*"  # one segment: any key of a free-keyed table


def pattern_segments(pattern: str) -> tuple[str, ...]:
    """``"wheelset.modes[].shape.*"`` -> ``("wheelset", "modes", "[]", "shape", "*")``."""
    out: list[str] = []
    for part in pattern.split("."):
        name = part.partition("[")[0]
        if name:
            out.append(name)
        out.extend(ITEM for _ in range(part.count(ITEM)))
    return tuple(out)


def pattern_text(segments: Sequence[str]) -> str:
    """Inverse of :func:`pattern_segments`."""
    out = ""
    for s in segments:
        out += ITEM if s == ITEM else ("." if out else "") + s
    return out


def pattern_matches(pattern: Sequence[str], location: Sequence[Any]) -> bool:
    """Whether a concrete location (keys and array indices) matches pattern segments:
    ``[]`` matches an index, ``*`` any key (never an index)."""
    if len(pattern) != len(location):
        return False
    for p, loc in zip(pattern, location, strict=True):
        if isinstance(loc, int):
            if p != ITEM:
                return False
        elif p not in (ANY, loc):
            return False
    return True


T = TypeVar("T")


class KeyIndex(Generic[T]):
    """Values by key pattern, looked up by a concrete location; an exact key wins over a
    ``*`` pattern."""

    def __init__(self, pairs: Iterable[tuple[str, T]]) -> None:
        patterns = [(pattern_segments(key), value) for key, value in pairs]
        self._patterns = sorted(patterns, key=lambda pv: pv[0].count(ANY))
        # the answer depends on a location's keys and on where it has indices, not on the
        # indices: one scan per such shape (200 modes are one shape, not 200 scans)
        self._found: dict[tuple[Any, ...], T | None] = {}

    def lookup(self, location: Sequence[Any]) -> T | None:
        """The value at a location such as ``("wheelset", "shafts", 0, "diameter")``."""
        shape = tuple(_INDEX if isinstance(loc, int) else loc for loc in location)
        try:
            return self._found[shape]
        except KeyError:
            pass
        found = next((v for s, v in self._patterns if pattern_matches(s, location)), None)
        self._found[shape] = found
        return found


_INDEX = object()  # an array index in KeyIndex's shapes of locations


@dataclass(frozen=True)
class NotInFile:
    """Marks a schema field that is no key of the file (a validator fills it from other keys):
    :func:`field_quantities` leaves it out. ``why`` says where its values come from."""

    why: str


@dataclass(frozen=True)
class FieldQuantity:
    """A numeric key pattern of a schema, the quantity its field declares (None: it declares
    none, which tests/unit/test_field_metadata.py refuses) and the field (``"ShaftSpec.bore"``)."""

    key: str
    quantity: Quantity | None
    field: str


@dataclass(frozen=True)
class FieldQuantities:
    """Every numeric key pattern of a schema in schema order, looked up by key or location."""

    fields: tuple[FieldQuantity, ...]

    def declared(self) -> tuple[tuple[str, Quantity], ...]:
        """``(key pattern, quantity)`` of every field that declares one, in schema order."""
        return tuple((f.key, f.quantity) for f in self.fields if f.quantity is not None)

    def lookup(self, location: Sequence[Any]) -> Quantity | None:
        """The quantity at a location such as ``("wheelset", "shafts", 0, "diameter")``;
        an exact key wins over a ``*`` pattern."""
        return self._index.lookup(location)

    @cached_property
    def _index(self) -> KeyIndex[Quantity]:
        return KeyIndex(self.declared())


def _is_number_type(annotation: Any) -> bool:
    if typing.get_origin(annotation) is Literal:
        return any(
            isinstance(a, int | float) and not isinstance(a, bool)
            for a in typing.get_args(annotation)
        )
    if isinstance(annotation, type) and not issubclass(annotation, bool | enum.Enum):
        return issubclass(annotation, int | float)
    return False


def _field_quantity(metadata: Sequence[Any]) -> Quantity | None:
    return next((m for m in metadata if isinstance(m, Quantity)), None)


def _walk(
    annotation: Any,
    prefix: tuple[str, ...],
    quantity: Quantity | None,
    owner: str,
    out: dict[str, FieldQuantity],
) -> None:
    origin = typing.get_origin(annotation)
    args = typing.get_args(annotation)
    if origin is Annotated:
        _walk(args[0], prefix, quantity or _field_quantity(args[1:]), owner, out)
    elif origin in (typing.Union, types.UnionType):
        for arg in args:
            if arg is not type(None):
                _walk(arg, prefix, quantity, owner, out)
    elif origin in (list, tuple, set, frozenset):
        for arg in args:
            if arg is not Ellipsis:
                _walk(arg, (*prefix, ITEM), quantity, owner, out)
    elif origin is dict:
        _walk(args[1], (*prefix, ANY), quantity, owner, out)
    elif isinstance(annotation, type) and issubclass(annotation, BaseModel):
        for name, info in annotation.model_fields.items():
            if any(isinstance(m, NotInFile) for m in info.metadata):
                continue
            where = f"{annotation.__name__}.{name}"
            key = (*prefix, info.alias or name)
            _walk(info.annotation, key, quantity or _field_quantity(info.metadata), where, out)
    elif _is_number_type(annotation):
        key = pattern_text(prefix)
        out.setdefault(key, FieldQuantity(key, quantity, owner))
    elif not (
        annotation in (str, bool, type(None))
        or origin is Literal
        or (isinstance(annotation, type) and issubclass(annotation, enum.Enum | Path))
    ):
        raise TypeError(f"field_quantities: unknown annotation {annotation!r} at {owner}")


@cache
def field_quantities(model: type[BaseModel]) -> FieldQuantities:
    """Every numeric key pattern of ``model`` (nested sections, arrays, free-keyed tables) in
    schema order, with the :class:`~dvatool.units.Quantity` its field declares."""
    out: dict[str, FieldQuantity] = {}
    _walk(model, (), None, model.__name__, out)
    return FieldQuantities(tuple(out.values()))
