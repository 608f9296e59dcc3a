"""The input file: the root :class:`Config` composed of every feature's section, and its rules.

Each feature package owns its section of the schema and its cross-key rules
(``<feature>/schema.py``; the criteria in :mod:`dvatool.criteria`); this module only composes
them and runs the rules in a fixed order, so the problem lines of a bad file always come out in
the same order. Every problem is one line naming the file, the key path and what was expected
(:mod:`dvatool.io.problems`); all problems of a file are collected before anything is computed.
"""

from functools import cache
from pathlib import Path
from typing import Annotated, Any

from pydantic import PrivateAttr, ValidationError, create_model

from dvatool.corrugation.schema import (
    ContactSpec,
    CreepSpec,
    OperationSpec,
    TrackSpec,
    VehicleSpec,
    WearSpec,
)
from dvatool.criteria import CriteriaSpec, criteria_problems
from dvatool.design.schema import DesignSpec, absorber_names, absorber_problems
from dvatool.durability.schema import ServiceSpec, service_problems
from dvatool.io.fields import NotInFile, Section, Text
from dvatool.io.problems import ConfigError, Problem, problems_from_validation
from dvatool.io.toml import read_toml
from dvatool.materials.schema import MaterialSpec, material_problems
from dvatool.measurements.schema import (
    MeasurementSpec,
    measurement_problems,
    measurement_stations,
)
from dvatool.model.schema import (
    WheelsetSpec,
    config_stations,
    wheelset_description_problems,
    wheelset_problems,
)
from dvatool.ring.schema import AbsorberSpec, has_rings, ring_problems
from dvatool.sensitivity.schema import SensitivitySpec, has_scatter, sensitivity_problems
from dvatool.simulate.schema import RigSpec, rig_problems

__all__ = [
    "Config",
    "has_rings",
    "has_scatter",
    "identify_only",
    "load_config",
    "parse_config",
    "semantic_problems",
]


class Config(Section):
    """A dvatool input file (docs/input-format.md documents every key)."""

    name: Text | None = None
    wheelset: WheelsetSpec
    absorbers: list[AbsorberSpec] = []
    materials: dict[str, MaterialSpec] = {}
    operation: OperationSpec | None = None
    contact: ContactSpec | None = None
    creep: CreepSpec | None = None
    vehicle: VehicleSpec | None = None
    track: TrackSpec | None = None
    wear: WearSpec | None = None
    rig: RigSpec | None = None
    design: DesignSpec = DesignSpec()
    criteria: CriteriaSpec | None = None
    sensitivity: SensitivitySpec | None = None
    measurements: list[MeasurementSpec] = []
    service: ServiceSpec | None = None

    _source: str = PrivateAttr(default="<config>")

    @property
    def source(self) -> str:
        """The file it was read from (:func:`load_config`), "<config>" when it was not: the
        name the Python API's errors give when no ``file`` is passed."""
        return self._source


_LEFT_OUT = Annotated[Any, NotInFile("a key this file leaves out: its default, never validated")]
_PARTIAL = "_Config_without__"  # the qualified name of a partial model: see _model_of


def _sections(data: dict[str, Any]) -> frozenset[str]:
    """The keys of :class:`Config` that a document gives (or whose type it must be checked
    against): all but the optional ones it leaves out."""
    fields = Config.model_fields
    return frozenset(k for k, f in fields.items() if k in data or f.is_required())


@cache
def _model_of(given: frozenset[str]) -> type[Config]:
    """The model that validates a document giving the keys ``given``: :class:`Config`, each
    optional key the document leaves out typed ``Any`` with its default (never validated; no
    key of the file for :func:`~dvatool.io.fields.field_quantities` and the plausibility).

    The same checks and the same error lines as ``Config``'s (a key left out is never
    validated), but pydantic builds the validator of the sections present only: a config
    without ``[rig]``, ``[track]``, ``[service]``, ``[criteria]`` ... does not pay for theirs
    (a third of a bench ``design``'s validation time). The class is ``Config``'s subclass, named
    ``Config`` (its qualified name says which keys it leaves out; it pickles by that name).
    """
    absent = sorted(k for k in Config.model_fields if k not in given)
    if not absent:
        return Config
    fields: dict[str, Any] = {
        k: (_LEFT_OUT, Config.model_fields[k].get_default(call_default_factory=False))
        for k in absent
    }
    model = create_model("Config", __base__=Config, __module__=__name__, **fields)
    model.__qualname__ = _PARTIAL + "__".join(absent)
    model.__doc__ = Config.__doc__
    return model


def __getattr__(name: str) -> Any:
    if name.startswith(_PARTIAL):  # a partial model, by its qualified name (unpickling)
        absent = set(name.removeprefix(_PARTIAL).split("__"))
        if absent <= set(Config.model_fields):
            return _model_of(frozenset(Config.model_fields) - absent)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def semantic_problems(config: Config, *, need_model: bool = True) -> list[Problem]:
    """Rules that involve more than one key (all of them, collected, in a fixed order).

    ``need_model=False`` (``dvatool identify``) accepts a ``[wheelset]`` without modes or
    shaft line when the config has ``[[measurements]]``: its stations are the ones the
    measurements and absorbers name, and the absorbers' design keys are not checked.
    """
    description = wheelset_description_problems(config.wheelset)
    ws = config.wheelset
    if description and ws.modes is None and ws.stations is None and config.measurements:
        if not need_model:
            return measurement_problems(
                config, measurement_stations(config), absorber_names(config)
            )
        return [
            Problem(
                "wheelset",
                f"{description[0].message}; a config with only [[measurements]] is for "
                "`dvatool identify` (its --write-config gives the modes)",
            )
        ]
    if description:
        return description  # without one description of the wheelset there are no stations
    stations = config_stations(config)
    return [
        *wheelset_problems(config.wheelset, stations),
        *absorber_problems(config, stations),
        *rig_problems(config, stations),
        *material_problems(config.materials, "materials"),
        *ring_problems(config),
        *criteria_problems(config),
        *sensitivity_problems(config),
        *measurement_problems(config, stations, absorber_names(config)),
        *service_problems(config, stations),
    ]


def parse_config(
    data: dict[str, Any], file: str = "<config>", *, need_model: bool = True
) -> Config:
    """Validate a parsed document: schema first, then the cross-key rules
    (``need_model``: see :func:`semantic_problems`)."""
    try:
        config = _model_of(_sections(data)).model_validate(data)
    except ValidationError as exc:
        raise ConfigError(file, problems_from_validation(exc, Config)) from None
    problems = semantic_problems(config, need_model=need_model)
    if problems:
        raise ConfigError(file, problems)
    return config


def identify_only(data: dict[str, Any]) -> bool:
    """Whether a TOML document is an identify-only config: ``[[measurements]]`` and a
    ``[wheelset]`` that describes no model (neither modes nor stations), which ``dvatool
    identify`` and ``dvatool batch`` read with ``need_model=False``."""
    ws = data.get("wheelset")
    described = isinstance(ws, dict) and ("modes" in ws or "stations" in ws)
    return bool(data.get("measurements")) and not described


def load_config(path: str | Path, *, need_model: bool = True, warn: bool = True) -> Config:
    """Read and validate a dvatool input file. Raises :class:`ConfigError` on bad input.

    ``warn``: each implausible value (:mod:`dvatool.plausibility`, a likely unit slip) is a
    ``warnings.warn`` of :class:`~dvatool.io.problems.DvatoolWarning` naming the file (the
    command line prints them itself).
    """
    import warnings

    config = parse_config(read_toml(path), str(path), need_model=need_model)
    config._source = str(path)
    if warn:
        from dvatool.io.problems import DvatoolWarning
        from dvatool.plausibility import plausibility_warnings

        for line in plausibility_warnings(config):
            warnings.warn(DvatoolWarning(f"{path}: {line}"), stacklevel=2)
    return config
