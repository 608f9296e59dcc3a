"""The fast path's cost in receptance evaluations per design (not a timing: a count)."""

from __future__ import annotations

import numpy as np

from dvatool.design.run import run_design
from dvatool.model.batch_receptance import ReceptanceKernel
from dvatool.sensitivity import run as sr
from dvatool.sensitivity import study as se


def test_few_evaluations_per_design(bench_config, monkeypatch):
    """A bench Monte Carlo (A1 scattered) costs about 15 evaluations of R (with derivatives)
    per design, not a dense grid of thousands; no design needs the eigenvalue fallback."""
    result = run_design(bench_config)
    study = se.make_study(result.model, result.station, result.absorbers)
    counts = {0: 0, 1: 0, 2: 0}
    evaluate = ReceptanceKernel.evaluate

    def counting(self, w, order):
        counts[order] += np.size(w)
        return evaluate(self, w, order)

    monkeypatch.setattr(ReceptanceKernel, "evaluate", counting)
    dists = [
        se.distribution(se.parameter("inertia"), uniform=0.02),
        se.distribution(se.parameter("stiffness"), uniform=0.1),
        se.distribution(se.parameter("damping"), uniform=0.2),
    ]
    n = 4000
    mc = sr.monte_carlo(study, dists, n, seed=0)
    assert mc.metrics.exact_poles == 0
    per_design = sum(counts.values()) / n
    assert per_design < 20, counts
