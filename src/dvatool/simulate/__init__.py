"""Time-domain roll-slip simulation of a wheelset on a roller rig (seed §5.2-5.4).

Modules: :mod:`~dvatool.simulate.model` (wheelset modes, absorbers, contacts, operating point
and linearisation), :mod:`~dvatool.simulate.integrate` (ETD2RK time integration, Radau
reference), :mod:`~dvatool.simulate.kernel` (the numba-compiled step loop),
:mod:`~dvatool.simulate.run` (config -> rig runs and their Figure 15 analysis),
:mod:`~dvatool.simulate.report` (payload, tables, time-history files) and
:mod:`~dvatool.simulate.plots`. The creep laws are those of :mod:`dvatool.wheelrail.creep`.
"""
