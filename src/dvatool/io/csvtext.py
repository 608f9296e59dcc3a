"""Small checks shared by the CSV readers (measurements, roughness): the delimiter, a number."""

from __future__ import annotations

import re


def delimiter_problem(header: str, first: tuple[int, str] | None) -> str | None:
    """A header that is not comma-separated: ``;`` (often with decimal commas) or tabs."""
    if "," in header and ";" not in header and "\t" not in header:
        return None
    sep = ";" if ";" in header else "\t" if "\t" in header else None
    if sep is None:
        return None
    what = "';'-delimited" if sep == ";" else "tab-delimited"
    comma = first is not None and re.search(r"\d,\d", first[1]) is not None
    return (
        f"the file is {what}"
        + (f" with decimal commas (line {first[0]}: {first[1].strip()[:40]!r})" if comma else "")
        + ": dvatool reads comma-separated values with a decimal point; export it so, or "
        + "replace "
        + ("the decimal commas by points, then " if comma else "")
        + f"the {'semicolons' if sep == ';' else 'tabs'} by commas"
    )


def is_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True
