"""The ``[[measurements]]`` section: measured driving-point receptances, and their rules.

Each entry names a file (CSV or universal file dataset 58, relative to the config file), the
station where it was measured and excited, the quantity it holds and the ``[[absorbers]]``
fitted during the test (docs/measurements.md).
"""

from collections.abc import Sequence
from typing import TYPE_CHECKING

from dvatool.io.fields import Section, Text
from dvatool.io.problems import Problem, did_you_mean
from dvatool.measurements.quantities import Convention, Quantity

if TYPE_CHECKING:
    from dvatool.config import Config


class MeasurementSpec(Section):
    name: Text
    file: Text  # .csv, .uff or .unv; relative to the config file
    station: Text  # measured and excited there (a driving point)
    quantity: Quantity = "rolling-receptance"
    absorbers: list[Text] = []  # names of the [[absorbers]] fitted during the test
    # the file's time dependence; "exp(-jwt)" files are conjugated on reading
    convention: Convention = "exp(+jwt)"
    # where the force was applied; None: at `station` (a driving point), else a transfer
    excitation: Text | None = None


def measurement_stations(config: "Config") -> list[str]:
    """Stations named by the measurements and absorbers, in order of first appearance (the
    stations of a config that describes no wheelset, for ``dvatool identify``)."""
    names: list[str] = []
    named = [m.station for m in config.measurements]
    named += [m.excitation for m in config.measurements if m.excitation is not None]
    for s in named + [a.station for a in config.absorbers]:
        if s not in names:
            names.append(s)
    return names


def measurement_problems(
    config: "Config", stations: list[str], absorbers: Sequence[str]
) -> list[Problem]:
    """Unique names, known stations, known and distinct absorbers, one file suffix we read."""
    out: list[Problem] = []
    seen: dict[str, int] = {}
    known = list(absorbers)  # every [[absorbers]] entry's name (design.schema.absorber_names)
    for i, m in enumerate(config.measurements):
        where = f"measurements[{i}]"
        if m.name in seen:
            out.append(
                Problem(
                    f"{where}.name",
                    f'duplicate measurement name "{m.name}" (already measurements[{seen[m.name]}])',
                )
            )
        seen.setdefault(m.name, i)
        if m.station not in stations:
            out.append(
                Problem(
                    f"{where}.station",
                    f'unknown station "{m.station}"{did_you_mean(m.station, stations)}; '
                    f"stations are {', '.join(stations)}",
                )
            )
        if m.excitation is not None and m.excitation not in stations:
            out.append(
                Problem(
                    f"{where}.excitation",
                    f'unknown station "{m.excitation}"{did_you_mean(m.excitation, stations)}; '
                    f"stations are {', '.join(stations)}",
                )
            )
        if m.excitation is not None and m.excitation != m.station and m.absorbers:
            out.append(
                Problem(
                    f"{where}.absorbers",
                    "a transfer measurement (excitation elsewhere) with absorbers: identify fits "
                    "absorbers from driving-point measurements only",
                )
            )
        if not m.file.lower().endswith((".csv", ".uff", ".unv")):
            out.append(
                Problem(f"{where}.file", f'expected a .csv, .uff or .unv file (got "{m.file}")')
            )
        for j, name in enumerate(m.absorbers):
            if name not in known:
                out.append(
                    Problem(
                        f"{where}.absorbers[{j}]",
                        f'unknown absorber "{name}"{did_you_mean(name, known)}; '
                        + (f"absorbers are {', '.join(known)}" if known else "no [[absorbers]]"),
                    )
                )
            elif name in m.absorbers[:j]:
                out.append(Problem(f"{where}.absorbers[{j}]", f'"{name}" listed twice'))
    return out
