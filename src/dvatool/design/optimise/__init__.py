"""Absorber optimisation on the full wheelset model: H-infinity, H2, loss factor, robust, joint.

Den Hartog's equal-peak rule (seed Eqs. 1-2) is exact only for an undamped single-mode host.
The functions here start from it and optimise the absorbers on the model as it is: every mode,
modal damping, the rigid-body mode and the other absorbers present, with the receptance engine
of :mod:`dvatool.model.receptance`. Each absorber's *target* is the band of its mode
(physics.md §2) in the rolling-direction receptance R at the response station. Criteria (all
relative to the wheelset without absorbers, so that several modes and hosts add up on one
scale):

``"h-infinity"``
    the resonance peak of |R| in the band (the attenuation's definition: the highest local
    maximum inside the band, a band edge only when there is none), so that the absorber is
    not spent on a band edge on the skirt of a neighbouring mode; worst over the response
    stations;
``"h2"``
    the integral of |R|^2 over the band, ``int |R|^2 d omega``;
``"loss-factor"``
    the H-infinity criterion with the damping tied to the stiffness by the material: the
    absorber's spring is a :class:`~dvatool.materials.spring.MaterialSpring`
    ``k*(omega) = law(omega, s)`` with one free scale s, so only the tuning is free (seed §3.4,
    physics.md §3); :func:`material_design` tunes any such spring and
    :func:`material_comparison` sets the result against the unconstrained optimum.

``frequency_scatter = delta`` makes any criterion robust: the host's torsional frequencies are
scaled together by s in [1 - delta, 1 + delta] (the wheelset's statistical scatter, seed §3.5)
and the worst s counts. Several absorbers are optimised one by one (each on its own mode, the
others present), then jointly (the sum of the targets' criteria) when ``joint``.

The package: :mod:`~dvatool.design.optimise.problem` (the objective: targets and their band
measures), :mod:`~dvatool.design.optimise.search` (the bounded Nelder-Mead searches and the
:class:`~dvatool.design.absorber.Optimisation` record of each optimised absorber),
:mod:`~dvatool.design.optimise.material` (material-constrained tuning).

References
----------
.. [1] O. Nishihara, T. Asami, "Closed-form solutions to the exact optimizations of dynamic
   vibration absorbers (minimizations of the maximum amplitude magnification factors)",
   J. Vib. Acoust. 124(4), 576-582, 2002. DOI: 10.1115/1.1500335
.. [2] G. B. Warburton, "Optimum absorber parameters for various combinations of response and
   excitation parameters", Earthquake Eng. Struct. Dyn. 10, 381-401, 1982.
   DOI: 10.1002/eqe.4290100304 (after S. H. Crandall, W. D. Mark, *Random Vibration in
   Mechanical Systems*, Academic Press, 1963).
"""

from dvatool.design.optimise.material import (
    loss_factor_design,
    material_comparison,
    material_design,
)
from dvatool.design.optimise.problem import scaled_model, scatter_scales
from dvatool.design.optimise.search import (
    Goal,
    Method,
    optimise_absorber,
    optimise_absorbers,
    worst_case_attenuation,
)

__all__ = [
    "Goal",
    "Method",
    "loss_factor_design",
    "material_comparison",
    "material_design",
    "optimise_absorber",
    "optimise_absorbers",
    "scaled_model",
    "scatter_scales",
    "worst_case_attenuation",
]
