"""``dvatool batch``'s input: paths (files, folders, globs) -> config ids -> picklable jobs.

Every file is read and parsed here, in the submitting process (see :class:`Job`).
"""

from __future__ import annotations

import glob
import os
import re
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from dvatool.io.files import OutputOptions


@dataclass(frozen=True)
class BatchOptions:
    """Options every analysis sees: write files at all, and whether with plots (in which
    format); with ``report`` also each config's ``report.html`` (``command``: the command line
    it records)."""

    write_files: bool = True
    plots: bool = False
    plot_format: str = "png"
    report: bool = False
    command: str = ""

    def output_options(self) -> OutputOptions:
        """What every feature's ``outputs`` writes for this batch (the same files as --out)."""
        return OutputOptions(plots=self.plots, plot_format=self.plot_format)


@dataclass(frozen=True)
class Job:
    """One config to run (picklable: it crosses process and machine boundaries).

    The submitting process reads and parses the file, so workers (a Dask cluster's machines)
    need no access to it and resolve no relative path against their own folder.
    """

    config_id: str
    file: str
    document: dict[str, Any] | None = None  # the parsed TOML, read by the submitting process
    errors: tuple[str, ...] = ()  # the file could not be read: an error record, no run
    text: str | None = None  # the file's text, read with --report (the report echoes it)
    analyses: tuple[str, ...] = ()  # empty: every registered analysis that applies
    timeout: float | None = None  # seconds, per config
    strict: bool = False  # criteria not evaluated count as failed
    options: BatchOptions = BatchOptions()
    # the config's [[measurements]], read here where the config is read (workers need no
    # access to the files); None: none, or the config is invalid (the worker says why)
    measurements: tuple[Any, ...] | None = None


_GLOB = re.compile(r"[*?\[]")


def expand_paths(paths: Iterable[str]) -> list[tuple[str, str]]:
    """Files, folders (every ``*.toml`` below, hidden folders skipped) and globs, as
    ``(path, problem)`` pairs sorted by path; ``problem`` is empty for a file to run."""
    found: dict[str, str] = {}
    seen: set[str] = set()

    def add(path: str, problem: str = "") -> None:
        key = os.path.realpath(path) if not problem else f"?{path}"
        if key not in seen:
            seen.add(key)
            found[path] = problem

    for raw in paths:
        p = Path(raw)
        if p.is_dir():
            tomls = sorted(
                q
                for q in p.rglob("*.toml")
                if not any(part.startswith(".") for part in q.relative_to(p).parts)
            )
            if not tomls:
                add(raw, "folder contains no .toml file")
            for q in tomls:
                add(str(q))
        elif p.exists() or p.is_symlink():
            add(raw)
        elif _GLOB.search(raw):
            matches = sorted(glob.glob(raw, recursive=True))
            files = [m for m in matches if not Path(m).is_dir()]
            if not files:
                add(raw, "pattern matches no file")
            for m in files:
                add(m)
        else:
            add(raw, "no such file or folder")
    return sorted(found.items())


_UNSAFE = re.compile(r"[^A-Za-z0-9._-]+")
RESERVED = {"summary.json", "summary.csv", "index.html"}  # file names of the batch itself


def config_ids(paths: list[str]) -> list[str]:
    """Folder names for configs: the file stem, with parent folders prepended where two
    configs share a stem (``configs-bench``, ``broken-bench``); unique and deterministic."""
    parts = [
        [_UNSAFE.sub("_", x) for x in Path(p).with_suffix("").parts if x not in ("/", ".", "..")]
        or ["config"]
        for p in paths
    ]
    depth = [1] * len(paths)
    while True:
        ids = ["-".join(pp[-d:]) for pp, d in zip(parts, depth, strict=True)]
        clashes = {i for i in ids if ids.count(i) > 1}
        grow = [k for k, i in enumerate(ids) if i in clashes and depth[k] < len(parts[k])]
        if not grow:
            break
        for k in grow:
            depth[k] += 1
    out: list[str] = []
    for i in ids:
        name = i.lstrip(".") or "config"
        if name in RESERVED:
            name += "-config"
        unique, n = name, 1
        while unique in out:
            n += 1
            unique = f"{name}-{n}"
        out.append(unique)
    return out


def read_document(path: str) -> tuple[dict[str, Any] | None, tuple[str, ...]]:
    """The parsed TOML of a config file, or the one-line problems of reading it."""
    from dvatool.io.problems import ConfigError
    from dvatool.io.toml import read_toml

    try:
        return read_toml(path), ()
    except ConfigError as exc:
        return None, tuple(exc.lines())


def make_jobs(paths: Iterable[str], **job_options: Any) -> list[Job]:
    """One job per config found in ``paths`` (see :func:`expand_paths`), files read here."""
    expanded = expand_paths(paths)
    ids = config_ids([p for p, _ in expanded])
    report = getattr(job_options.get("options"), "report", False)
    jobs = []
    for config_id, (path, problem) in zip(ids, expanded, strict=True):
        document, errors = (None, (f"{path}: {problem}",)) if problem else read_document(path)
        text = Path(path).read_text(encoding="utf-8-sig") if report and document else None
        measured = read_measurements(document, path) if document else None
        jobs.append(
            Job(config_id, path, document, errors, text, **job_options, measurements=measured)
        )
    return jobs


def read_measurements(document: dict[str, Any], path: str) -> tuple[Any, ...] | None:
    """The measured curves of a config's ``[[measurements]]``, read in the submitting process
    (relative paths from the config's folder), or None: none, or a config or file the worker
    will report on (it reads them again, and fails with the same lines as ``dvatool design``)."""
    if not document.get("measurements"):
        return None
    from dvatool.config import identify_only, parse_config
    from dvatool.io.problems import ConfigError
    from dvatool.measurements.data import load_measurements

    try:
        config = parse_config(document, path, need_model=not identify_only(document))
        return tuple(load_measurements(config, path))
    except (ConfigError, ArithmeticError, ValueError):
        return None
