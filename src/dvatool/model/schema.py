"""The ``[wheelset]`` section: modal data or a shaft line, and their cross-key rules.

A wheelset is described either by its modes (``[[wheelset.modes]]``: frequency, damping ratio,
modal inertia and shape at every station) or by a shaft line (``[[wheelset.stations]]`` joined
by ``[[wheelset.shafts]]``, solved by finite elements); docs/input-format.md documents every key.
"""

from typing import TYPE_CHECKING, Annotated, Any

from pydantic import BeforeValidator, WithJsonSchema
from pydantic_core import PydanticCustomError

from dvatool.io.fields import (
    DampingRatio,
    ElementCount,
    NonNegative,
    Number,
    Positive,
    Section,
    Text,
)
from dvatool.io.problems import Problem, did_you_mean, show_value
from dvatool.units import (
    CM,
    COUNT,
    COUNTED,
    DAMPING_RATIO,
    DENSITY,
    FREQUENCY,
    G_CM3,
    GPA,
    INERTIA,
    KG_CM2,
    LENGTH,
    MASS,
    MM,
    MODULUS,
    MPA,
    PERCENT,
    SHAPE,
    Quantity,
)

if TYPE_CHECKING:
    from dvatool.config import Config


MODAL_DAMPING = Quantity(
    DAMPING_RATIO, plausible=(0.0, 0.2), what="a modal damping ratio", slips=(PERCENT,)
)
_SHAFT_LENGTH = (MM, CM)


class ModeSpec(Section):
    frequency: Annotated[  # 0 for the rigid-body mode
        NonNegative,
        Quantity(
            FREQUENCY,
            unchecked="plausibility checks the first torsion frequency only "
            "(FIRST_TORSION): the high modes of a finite-element line reach kHz",
        ),
    ]
    damping_ratio: Annotated[DampingRatio | None, MODAL_DAMPING] = None  # torsional modes
    modal_inertia: Annotated[
        Positive,
        Quantity(
            INERTIA,
            unchecked="plausibility checks the effective inertia mu / max(phi)^2 of the "
            "rigid-body mode and mode 1 (EFFECTIVE_INERTIA): mu depends on the normalisation",
        ),
    ]
    shape: Annotated[  # amplitude at each station
        dict[str, Number],
        Quantity(SHAPE, unchecked="a mode-shape amplitude: its normalisation is free"),
    ]


class StationSpec(Section):
    name: Text
    inertia: Annotated[
        NonNegative,
        Quantity(
            INERTIA,
            plausible=(1e-5, 2000.0),
            what="a station inertia",
            slips=(KG_CM2,),
            zero_ok=True,
        ),
    ] = 0.0
    mass: Annotated[  # for bending (docs/bending.md)
        NonNegative | None,
        Quantity(MASS, plausible=(0.0, 2000.0), what="a station mass", zero_ok=True),
    ] = None
    diametral_inertia: Annotated[  # about a diameter, for bending
        NonNegative | None,
        Quantity(
            INERTIA,
            plausible=(1e-5, 1000.0),
            what="a station diametral inertia",
            slips=(KG_CM2,),
            zero_ok=True,
        ),
    ] = None


class ShaftSpec(Section):
    between: tuple[Text, Text]
    length: Annotated[
        Positive,
        Quantity(
            LENGTH, plausible=(0.005, 3.0), what="an axle segment length", slips=_SHAFT_LENGTH
        ),
    ]
    diameter: Annotated[
        Positive,
        Quantity(LENGTH, plausible=(0.02, 0.3), what="an axle diameter", slips=_SHAFT_LENGTH),
    ]
    bore: Annotated[
        NonNegative,
        Quantity(
            LENGTH,
            plausible=(0.005, 0.2),
            what="an axle bore",
            slips=_SHAFT_LENGTH,
            zero_ok=True,
        ),
    ] = 0.0
    shear_modulus: Annotated[
        Positive,
        Quantity(
            MODULUS,
            plausible=(2.0e10, 1.2e11),
            what="an axle's shear modulus",
            slips=(GPA, MPA),
        ),
    ]
    density: Annotated[
        Positive,
        Quantity(DENSITY, plausible=(1500.0, 20000.0), what="an axle's density", slips=(G_CM3,)),
    ]
    elements: Annotated[ElementCount, Quantity(COUNT, unchecked=COUNTED)] = 10
    youngs_modulus: Annotated[  # for bending (docs/bending.md)
        Positive | None,
        Quantity(
            MODULUS, plausible=(5.0e10, 3.2e11), what="an axle's Young's modulus", slips=(GPA, MPA)
        ),
    ] = None


class DampingSpec(Section):
    ratio: Annotated[DampingRatio, MODAL_DAMPING] = 0.005  # every torsional mode
    ratios: Annotated[list[DampingRatio], MODAL_DAMPING] = []  # per torsional mode, from 1


def as_station_list(value: Any) -> list[str]:
    """A station name or a non-empty list of them (``"wheel_left"`` or ``["wheel_left",
    "wheel_right"]``), as a list."""
    if isinstance(value, str):
        return [value]
    if not isinstance(value, list):
        raise PydanticCustomError(
            "dva_stations",
            'expected a station name or a list of them, e.g. ["wheel_left", "wheel_right"] '
            "(got {value})",
            {"value": show_value(value)},
        )
    if not value:
        raise PydanticCustomError(
            "dva_stations",
            'an empty list: give at least one station, e.g. ["wheel_left", "wheel_right"]',
            {},
        )
    bad = [show_value(v) for v in value if not isinstance(v, str)]
    if bad:
        raise PydanticCustomError(
            "dva_stations",
            "expected station names (strings) (got {value})",
            {"value": ", ".join(bad)},
        )
    return list(value)


# the JSON Schema says what the validator takes: one name or a non-empty list of names
StationList = Annotated[
    list[str],
    BeforeValidator(as_station_list),
    WithJsonSchema(
        {
            "anyOf": [
                {"type": "string"},
                {"type": "array", "items": {"type": "string"}, "minItems": 1},
            ]
        }
    ),
]


class WheelsetSpec(Section):
    rolling_radius: Annotated[
        Positive,
        Quantity(LENGTH, plausible=(0.04, 0.7), what="a wheel rolling radius", slips=(MM, CM)),
    ]
    response_station: StationList | None = None  # one station or a list: each is evaluated
    modes: list[ModeSpec] | None = None
    stations: list[StationSpec] | None = None
    shafts: list[ShaftSpec] | None = None
    damping: DampingSpec | None = None


# --------------------------------------------------------------------------------------------
# Stations
# --------------------------------------------------------------------------------------------


def config_stations(config: "Config") -> list[str]:
    """Station names in file order (shaft line) or in order of first appearance (modes)."""
    ws = config.wheelset
    if ws.stations is not None:
        return [s.name for s in ws.stations]
    names: list[str] = []
    for mode in ws.modes or []:
        names += [s for s in mode.shape if s not in names]
    return names


def axle_positions(ws: WheelsetSpec) -> dict[str, float] | None:
    """Axial position of each station [m] along a shaft line that is one chain of shafts,
    from the end station met first in file order; None for modal data or a branched line."""
    if ws.stations is None or not ws.shafts:
        return None
    links: dict[str, list[tuple[str, float]]] = {s.name: [] for s in ws.stations}
    for shaft in ws.shafts:
        a, b = shaft.between
        links[a].append((b, shaft.length))
        links[b].append((a, shaft.length))
    if any(len(v) > 2 for v in links.values()):
        return None
    ends = [name for name, v in links.items() if len(v) == 1]
    if not ends:
        return None
    positions = {ends[0]: 0.0}
    here = ends[0]
    while True:
        step = [(n, length) for n, length in links[here] if n not in positions]
        if not step:
            break
        nxt, length = step[0]
        positions[nxt] = positions[here] + length
        here = nxt
    return positions if len(positions) == len(links) else None


def default_response_station(stations: list[str]) -> str:
    """The first station whose name starts with "wheel", else the first station."""
    for name in stations:
        if name.lower().startswith("wheel"):
            return name
    return stations[0]


# --------------------------------------------------------------------------------------------
# Cross-key rules
# --------------------------------------------------------------------------------------------


def wheelset_description_problems(ws: WheelsetSpec) -> list[Problem]:
    """The problem of a wheelset described both ways or not at all (else nothing)."""
    if ws.modes is not None and ws.stations is not None:
        return [
            Problem(
                "wheelset",
                "give either [[wheelset.modes]] or [[wheelset.stations]], never both",
            )
        ]
    if ws.modes is None and ws.stations is None:
        return [
            Problem(
                "wheelset",
                "missing a description: give [[wheelset.modes]] (modal data) or "
                "[[wheelset.stations]] with [[wheelset.shafts]] (a shaft line)",
            )
        ]
    return []


def wheelset_problems(ws: WheelsetSpec, stations: list[str]) -> list[Problem]:
    """Cross-key rules of a ``[wheelset]`` described one way (modes or a shaft line)."""
    out: list[Problem] = []
    if ws.modes is not None:
        out += modal_problems(ws)
        if ws.shafts is not None:
            out.append(Problem("wheelset.shafts", "only with [[wheelset.stations]] (a shaft line)"))
    else:
        out += shaft_line_problems(ws)
    given = ws.response_station or []
    seen: set[str] = set()
    for i, name in enumerate(given):
        where = "wheelset.response_station" + (f"[{i}]" if len(given) > 1 else "")
        if name not in stations:
            out.append(
                Problem(
                    where,
                    f'unknown station "{name}"{did_you_mean(name, stations)}; '
                    f"stations are {', '.join(stations)}",
                )
            )
        elif name in seen:
            out.append(Problem(where, f'"{name}" is listed twice'))
        seen.add(name)
    return out


def shaft_line_problems(ws: WheelsetSpec) -> list[Problem]:
    """Shaft-line rules: unique station names, shafts joining known stations, one connected line."""
    out: list[Problem] = []
    stations = ws.stations or []
    names = [s.name for s in stations]
    seen: dict[str, int] = {}
    for i, name in enumerate(names):
        if name in seen:
            out.append(
                Problem(
                    f"wheelset.stations[{i}].name",
                    f'duplicate station name "{name}" (already stations[{seen[name]}])',
                )
            )
        else:
            seen[name] = i
    if not ws.shafts:
        if len(stations) > 1:
            out.append(
                Problem("wheelset.shafts", "missing: a shaft line needs [[wheelset.shafts]]")
            )
        elif len(stations) == 1:
            out.append(Problem("wheelset.stations", "a shaft line needs at least two stations"))
        return out
    for i, shaft in enumerate(ws.shafts):
        for j, end in enumerate(shaft.between):
            if end not in seen:
                out.append(
                    Problem(
                        f"wheelset.shafts[{i}].between[{j}]",
                        f'unknown station "{end}"{did_you_mean(end, names)}; '
                        f"stations are {', '.join(names)}",
                    )
                )
        if shaft.between[0] == shaft.between[1]:
            out.append(
                Problem(
                    f"wheelset.shafts[{i}].between",
                    f'a shaft must join two different stations (got "{shaft.between[0]}" twice)',
                )
            )
        if shaft.bore >= shaft.diameter:
            out.append(
                Problem(
                    f"wheelset.shafts[{i}].bore",
                    f"must be < diameter {show_value(shaft.diameter)} "
                    f"(got {show_value(shaft.bore)})",
                )
            )
    if out:
        return out
    # connectivity (union-find over the stations)
    parent = {n: n for n in names}

    def root(n: str) -> str:
        while parent[n] != n:
            parent[n] = parent[parent[n]]
            n = parent[n]
        return n

    for shaft in ws.shafts:
        parent[root(shaft.between[0])] = root(shaft.between[1])
    groups: dict[str, list[str]] = {}
    for n in names:
        groups.setdefault(root(n), []).append(n)
    if len(groups) > 1:
        parts = " | ".join("{" + ", ".join(g) + "}" for g in groups.values())
        out.append(
            Problem(
                "wheelset.shafts",
                f"the shaft line is disconnected: no shaft joins {parts}",
            )
        )
    if ws.damping is not None and len(ws.damping.ratios) > len(names) + sum(
        s.elements - 1 for s in ws.shafts
    ):
        out.append(Problem("wheelset.damping.ratios", "more ratios than the model has modes"))
    return out


RIGID_SHAPE_RTOL = 1e-6  # -, relative: a rigid-body shape's amplitudes are equal to this


def rigid_shape_equal(values: list[float]) -> bool:
    """Whether a rigid-body shape's amplitudes are equal: max |v - v_0| <= 1e-6 max |v|."""
    if not values:
        return True
    scale = max(abs(v) for v in values)
    return max(abs(v - values[0]) for v in values) <= RIGID_SHAPE_RTOL * scale


def modal_problems(ws: WheelsetSpec) -> list[Problem]:
    """Modal-data rules: one rigid-body mode at most, every station in every shape, damping."""
    out: list[Problem] = []
    modes = ws.modes or []
    if not modes:
        return [Problem("wheelset.modes", "must list at least one mode")]
    names: list[str] = []
    for mode in modes:
        names += [s for s in mode.shape if s not in names]
    rigid = [i for i, m in enumerate(modes) if m.frequency == 0.0]
    for i in rigid[1:]:
        out.append(
            Problem(
                f"wheelset.modes[{i}].frequency",
                f"a second rigid-body mode (frequency 0; the first is modes[{rigid[0]}])",
            )
        )
    for i, mode in enumerate(modes):
        if not mode.shape:
            out.append(Problem(f"wheelset.modes[{i}].shape", "must give at least one station"))
            continue
        missing = [s for s in names if s not in mode.shape]
        if missing:
            out.append(
                Problem(
                    f"wheelset.modes[{i}].shape",
                    f"missing station(s) {', '.join(missing)} (every mode must give every "
                    "station; write 0.0 at a node)",
                )
            )
        if all(v == 0.0 for v in mode.shape.values()):
            out.append(Problem(f"wheelset.modes[{i}].shape", "all amplitudes are 0"))
        if mode.frequency > 0.0 and mode.damping_ratio is None:
            out.append(Problem(f"wheelset.modes[{i}].damping_ratio", "missing required key"))
        if mode.frequency == 0.0 and not rigid_shape_equal(list(mode.shape.values())):
            out.append(
                Problem(
                    f"wheelset.modes[{i}].shape",
                    "a rigid-body mode (frequency 0) turns every station alike: amplitudes "
                    f"must be equal to a relative {RIGID_SHAPE_RTOL:g} "
                    f"(got {', '.join(show_value(v) for v in mode.shape.values())}); write the "
                    "same amplitude at every station, e.g. 1.0",
                )
            )
    freqs = sorted(m.frequency for m in modes if m.frequency > 0)
    for a, b in zip(freqs[:-1], freqs[1:], strict=True):
        if b == a:
            out.append(
                Problem("wheelset.modes", f"two modes with the same frequency {show_value(a)} Hz")
            )
    if ws.damping is not None:
        out.append(
            Problem(
                "wheelset.damping",
                "only for a shaft line; with [[wheelset.modes]] give damping_ratio per mode",
            )
        )
    return out


def bending_problems(ws: WheelsetSpec, *, needed_by: str = "bending") -> list[Problem]:
    """What a bending model of ``ws`` lacks: a shaft line, every station's ``mass`` and
    ``diametral_inertia``, every shaft's ``youngs_modulus`` (one problem per missing key), a
    Poisson's ratio E / (2 G) - 1 in [0, 0.5) (a metal's; else a unit slip), and one chain of
    shafts."""
    if ws.stations is None:
        return [
            Problem(
                "wheelset.stations",
                f"{needed_by} needs a shaft line ([[wheelset.stations]] and "
                "[[wheelset.shafts]]), not modal data",
            )
        ]
    out: list[Problem] = []
    for i, st in enumerate(ws.stations):
        for key in ("mass", "diametral_inertia"):
            if getattr(st, key) is None:
                unit = "kg" if key == "mass" else "kg m^2"
                out.append(
                    Problem(
                        f"wheelset.stations[{i}].{key}",
                        f'missing (needed by {needed_by}: station "{st.name}"\'s {key} [{unit}]'
                        + (", a thin disc has J_d ~ inertia / 2" if key != "mass" else "")
                        + ")",
                    )
                )
    for i, sh in enumerate(ws.shafts or []):
        if sh.youngs_modulus is None:
            out.append(
                Problem(
                    f"wheelset.shafts[{i}].youngs_modulus",
                    f"missing (needed by {needed_by}: E [Pa], e.g. 2.1e11 for axle steel)",
                )
            )
            continue
        nu = sh.youngs_modulus / (2.0 * sh.shear_modulus) - 1.0
        if not 0.0 <= nu < 0.5:
            out.append(
                Problem(
                    f"wheelset.shafts[{i}].youngs_modulus",
                    f"with shear_modulus {show_value(sh.shear_modulus)} it gives Poisson's "
                    f"ratio E / (2 G) - 1 = {nu:.3g}, expected in [0, 0.5) (got "
                    f"{show_value(sh.youngs_modulus)}; a unit slip?)",
                )
            )
    if not out and axle_positions(ws) is None:
        out.append(
            Problem("wheelset.shafts", f"{needed_by} needs the shafts as one chain (it branches)")
        )
    return out


def has_bending(ws: WheelsetSpec) -> bool:
    """Whether ``ws`` describes a shaft line with everything bending needs."""
    return ws.stations is not None and not bending_problems(ws)
