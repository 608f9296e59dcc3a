"""The analyses of one config, run once each by the same calls as their commands.

A report section asks :class:`Analyses` for a feature's result (``design()``, ``rings()``,
...); the first ask runs the feature's own ``run`` exactly as its command does, later asks get
the same object. Nothing here computes physics. ``dvatool batch --report`` hands in the
results its analyses already computed (``seed``), so a report adds no second run of them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from dvatool.config import has_rings, has_scatter

if TYPE_CHECKING:
    from dvatool.config import Config
    from dvatool.corrugation.run import CorrugationResult
    from dvatool.design.run import DesignResult
    from dvatool.materials.models import MaterialLibrary
    from dvatool.ring.records import RingResult
    from dvatool.sensitivity.run import MonteCarlo, Sweep
    from dvatool.sensitivity.study import Study

# the defaults of the commands whose results a report shows (the tests compare with them)
FIGURE8_RANGE = (0.5, 1.5)  # dvatool sensitivity --parameter inertia: --range default
CORRUGATION_INERTIA_RATIOS = (0.0, 0.05, 11)  # dvatool corrugation --inertia-ratio default


def threshold_db(config: Config) -> float:
    """``[sensitivity] threshold_db``, else the command's default 15 dB. [dB]"""
    return config.sensitivity.threshold_db if config.sensitivity is not None else 15.0


@dataclass
class Analyses:
    """Memoised results of one config's analyses.

    Parameters
    ----------
    config : the validated config.
    file : its path, as the commands name it in messages.
    text : the file's text (the report echoes it).
    library : the material library (``dvatool ring --materials``); None: shipped + config's.
    seed : results computed already, by analysis name (``"design"``, ``"ring"``,
        ``"monte-carlo"``: the names of ``dvatool batch``'s analyses).
    """

    config: Config
    file: str = "<config>"
    text: str = ""
    library: MaterialLibrary | None = None
    seed: dict[str, Any] = field(default_factory=dict)
    _cache: dict[str, Any] = field(default_factory=dict, init=False, repr=False)

    def __post_init__(self) -> None:
        self._cache.update({k: v for k, v in self.seed.items() if v is not None})
        if "monte-carlo" in self._cache:  # the study it ran on is the sensitivity study
            self._cache.setdefault("study", self._cache["monte-carlo"].study)

    def get(self, name: str, compute: Callable[[], Any]) -> Any:
        """The result called ``name``, computed by ``compute()`` on the first call only.

        A sensitivity study's own error (``SensitivityError``) becomes a ``ConfigError`` of the
        file, as in ``dvatool batch``.
        """
        if name not in self._cache:
            from dvatool.io.problems import ConfigError, Problem
            from dvatool.sensitivity.study import SensitivityError

            try:
                self._cache[name] = compute()
            except SensitivityError as exc:
                raise ConfigError(self.file, [Problem("sensitivity", str(exc))]) from None
        return self._cache[name]

    def materials(self) -> MaterialLibrary:
        from dvatool.materials.models import material_library

        return self.get("materials", lambda: self.library or material_library(self.config, []))

    def design(self) -> DesignResult:
        """``dvatool design``."""
        from dvatool.design.run import run_design

        return self.get("design", lambda: run_design(self.config, self.file))

    def measurements(self) -> list[Any]:
        """The config's ``[[measurements]]``, read as ``dvatool design`` reads them (none for
        a config without)."""
        if not self.config.measurements:
            return []
        from dvatool.measurements.data import load_measurements

        return self.get("measurements", lambda: load_measurements(self.config, self.file))

    def rings(self) -> RingResult:
        """``dvatool ring``."""
        from dvatool.ring.run import run_rings

        return self.get("ring", lambda: run_rings(self.config, self.materials(), self.file))

    def study(self) -> Study:
        """The study of ``dvatool sensitivity``: the realised rings, or the design."""
        from dvatool.sensitivity import study as se

        def compute() -> Study:
            if has_rings(self.config):
                return se.ring_study(
                    self.config, self.materials(), file=self.file, rings=self.rings()
                )[0]
            d = self.design()
            return se.make_study(d.model, d.station, d.absorbers)

        return self.get("study", compute)

    def inertia_sweep(self) -> Sweep:
        """``dvatool sensitivity FILE --parameter inertia`` (seed Figure 8)."""
        from dvatool.sensitivity.run import sweep, sweep_grids
        from dvatool.sensitivity.study import parameter

        def compute() -> Sweep:
            study = self.study()
            p = parameter("inertia")
            values = sweep_grids(study, [p], [FIGURE8_RANGE])
            return sweep(study, [p], values, threshold_db=threshold_db(self.config))

        return self.get("inertia-sweep", compute)

    def monte_carlo(self) -> MonteCarlo:
        """``dvatool sensitivity FILE --monte-carlo N --seed S`` with ``N``, ``S`` of
        ``[sensitivity]`` (``samples``, ``seed``), as ``dvatool batch`` runs it."""
        from dvatool.sensitivity import study as se
        from dvatool.sensitivity.run import monte_carlo

        spec = self.config.sensitivity

        def compute() -> MonteCarlo:
            return monte_carlo(
                self.study(),
                se.scatter_distributions(spec.scatter),
                spec.samples,
                seed=spec.seed,
                threshold_db=spec.threshold_db,
                workers=1,
            )

        return self.get("monte-carlo", compute)

    def corrugation(self) -> CorrugationResult:
        """``dvatool corrugation`` with its default grids."""
        from dvatool.corrugation.run import run_corrugation

        def compute() -> CorrugationResult:
            return run_corrugation(
                self.config,
                self.file,
                inertia_ratios=np.linspace(*CORRUGATION_INERTIA_RATIOS),
                design=self.design(),
            )

        return self.get("corrugation", compute)

    def figures(self) -> dict[str, float]:
        """The named figures ``[criteria]`` limits, of every analysis ``dvatool batch`` runs on
        this config (design; ring with rings; Monte Carlo with a scatter)."""
        from dvatool.criteria import figures_of, merge_figures

        out: dict[str, float] = {}
        merge_figures(out, figures_of("design", self.design()))
        if has_rings(self.config):
            merge_figures(out, figures_of("ring", self.rings()))
        if has_scatter(self.config):
            merge_figures(out, figures_of("monte-carlo", self.monte_carlo()))
        return out
