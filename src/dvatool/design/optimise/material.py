"""Material-constrained tuning: the best absorber whose damping its material fixes (seed §3.4).

The absorber's spring is a :class:`~dvatool.materials.spring.MaterialSpring`
``k*(omega) = law(omega, s)`` with one free scale s, so only the tuning is free (physics.md §3).
A constant loss factor eta, ``k_a (1 + j eta)`` (hysteretic) or ``c_a = eta k_a / omega_a``
(Voigt), and a viscoelastic ring's ``g G*(f, T)`` (:mod:`dvatool.ring.mounted`) are three
such springs; :func:`material_design` tunes any of them (the "loss-factor" goal of
:func:`~dvatool.design.optimise.search.optimise_absorbers`) and :func:`material_comparison`
sets the result against the unconstrained H-infinity optimum of the same inertia.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from dvatool.design.absorber import Absorber, MaterialComparison, worst_attenuation
from dvatool.design.optimise.problem import OptimisationProblem, grid_damping
from dvatool.design.optimise.search import FreeParameters, Goal, minimise, optimise_absorbers
from dvatool.materials.spring import DampingModel, MaterialSpring, loss_factor_spring
from dvatool.model.receptance import Spring
from dvatool.model.wheelset import TWO_PI, TorsionModel


def material_comparison(
    model: TorsionModel,
    absorbers: Sequence[Absorber],
    index: int,
    station: str | Sequence[str],
    *,
    springs: Sequence[Spring | None] | None = None,
    xatol: float = 1e-6,
    min_damping: float | None = None,
) -> MaterialComparison:
    """A material-constrained absorber against the unconstrained H-infinity optimum.

    ``absorbers[index]`` (its spring ``springs[index]``, or its own k_a (1 + j eta) + j omega
    c_a) is compared with the best free (k_a, c_a) of the same inertia, started from its
    tuning with the Kelvin-Voigt equivalent of its damping there; the other absorbers stay
    installed as given (physics.md §3: the equal-peak optimum needs eta = 2 zeta_opt).

    Parameters
    ----------
    model : the wheelset.
    absorbers : the absorbers as installed; ``absorbers[index]`` carries k_a and c_a at its
        tuning when it has a spring.
    index : the absorber to compare.
    station : response station, or several (the worst of them counts).
    springs : frequency-dependent springs, one per absorber or None.
    xatol : Nelder-Mead tolerance of the unconstrained search. [-]
    min_damping : damping ratio that sets the peak grid (default: from the absorbers). [-]

    Returns
    -------
    MaterialComparison: the given and the needed loss factor, the unconstrained optimum's
    attenuation of the absorber's mode and what the given absorber loses against it.
    """
    a = absorbers[index]
    springs = list(springs) if springs is not None else [None] * len(absorbers)
    omega_a = TWO_PI * a.tuned_frequency_hz
    spring = springs[index]
    kappa = complex(
        spring(np.array([omega_a]))[0]
        if spring is not None
        else a.stiffness * (1.0 + 1j * a.loss_factor) + 1j * omega_a * a.damping
    )
    seed = replace(a, damping=kappa.imag / omega_a, loss_factor=0.0)
    installed = [*absorbers[:index], seed, *absorbers[index + 1 :]]
    others = [*springs[:index], None, *springs[index + 1 :]]
    problem = OptimisationProblem(model, installed, station, others)
    free = FreeParameters(index, seed.stiffness, seed.damping)
    zmin = grid_damping(model, installed) if min_damping is None else min_damping
    target = problem.target(a.mode, "peak", np.ones(1), zmin)
    out = minimise(problem, [free], [target], np.zeros(2), xatol=xatol)
    k, c, _, _ = free.apply(out.z)
    best = replace(seed, stiffness=k, damping=c)
    installed[index] = best
    att_free = worst_attenuation(model, installed, a.mode, station, springs=others).attenuation_db
    att = worst_attenuation(model, absorbers, a.mode, station, springs=springs).attenuation_db
    return MaterialComparison(
        loss_factor_given=float(kappa.imag / kappa.real),
        loss_factor_needed=float(2.0 * best.damping_ratio),
        attenuation_unconstrained_db=att_free,
        attenuation_lost_db=None if att_free is None or att is None else att_free - att,
    )


def material_design(
    model: TorsionModel,
    absorber: Absorber,
    station: str | Sequence[str],
    spring: MaterialSpring,
    *,
    others: Sequence[Absorber] = (),
    springs: Sequence[Spring | None] | None = None,
    frequency_scatter: float = 0.0,
    xatol: float = 1e-6,
    compare_unconstrained: bool = True,
) -> Absorber:
    """Material-constrained optimum: the best tuning of one absorber whose spring is
    ``k*(omega) = spring.law(omega, s)``.

    Only the scale s is free (seed §3.4: "stiffness and damping properties of viscoelastic
    materials cannot be chosen independently"); it minimises the largest peak of |R| in the
    mode's band with every other absorber installed, by the bounded search of
    :func:`optimise_absorbers` (s within a factor 4 of the start, which gives ``absorber``'s
    stiffness at its tuning). A constant loss factor (:func:`loss_factor_design`) and a
    viscoelastic ring (:mod:`dvatool.ring.run`) are both designed here.

    Parameters
    ----------
    model : the wheelset.
    absorber : the absorber (inertia, mode, station, starting stiffness: normally its
        equal-peak design).
    station : response station, or several (the worst of them counts).
    spring : the material's spring law.
    others : other absorbers installed (kept fixed).
    springs : frequency-dependent springs of ``others`` (one per other absorber or None).
    frequency_scatter : robust design against this relative scatter of the host. [-]
    xatol : tolerance on log s. [-]
    compare_unconstrained : also report :func:`material_comparison`.

    Returns
    -------
    Absorber: k_a, c_a and eta at the tuning (:meth:`MaterialSpring.absorber_parameters`;
    the scale is ``spring.scale_for(k_a, omega_a)``), its
    :class:`~dvatool.design.absorber.Optimisation` record as in :func:`optimise_absorbers`.
    """
    goal = Goal("loss-factor", frequency_scatter=frequency_scatter, spring=spring)
    return optimise_absorbers(
        model,
        [absorber, *others],
        station,
        [goal] + [None] * len(others),
        xatol=xatol,
        springs=None if springs is None else [None, *springs],
        compare_unconstrained=compare_unconstrained,
    )[0]


def loss_factor_design(
    model: TorsionModel,
    absorber: Absorber,
    station: str | Sequence[str],
    loss_factor: float,
    *,
    damping_model: DampingModel = "hysteretic",
    others: Sequence[Absorber] = (),
    frequency_scatter: float = 0.0,
) -> Absorber:
    """Best tuning of one absorber whose damping comes from a material of loss factor eta.

    :func:`material_design` with the spring ``k_a (1 + j eta)`` (hysteretic) or Kelvin-Voigt
    with ``c_a = eta k_a / omega_a`` (physics.md §3). ``absorber`` gives the inertia and the
    starting tuning (normally its equal-peak design).

    Parameters
    ----------
    model : the wheelset.
    absorber : the absorber (inertia, mode, station, starting stiffness).
    station : response station, or several (the worst of them counts).
    loss_factor : eta of the material at the working frequency and temperature. [-]
    damping_model : "hysteretic" or "voigt".
    others : other absorbers installed (kept fixed).
    frequency_scatter : robust design against this relative scatter of the host. [-]

    Returns
    -------
    Absorber with its :class:`~dvatool.design.absorber.Optimisation` record as in
    :func:`optimise_absorbers`, including the ``comparison`` with the unconstrained optimum.
    """
    spring = loss_factor_spring(loss_factor, damping_model, absorber.inertia)
    return material_design(
        model, absorber, station, spring, others=others, frequency_scatter=frequency_scatter
    )
