"""Corrugation growth: track, contact, creep and the linear growth model (physics.md §4, §4a).

Modules: :mod:`~dvatool.corrugation.track` (vertical and longitudinal rail receptances),
:mod:`~dvatool.corrugation.growth` (seed Eqs. 12-16, grinding intervals),
:mod:`~dvatool.corrugation.run`, :mod:`~dvatool.corrugation.report` and
:mod:`~dvatool.corrugation.plots`. Contact and creep are shared with :mod:`dvatool.simulate`:
:mod:`dvatool.wheelrail.contact` (Hertz) and :mod:`dvatool.wheelrail.creep` (creep laws and
their derivatives).
"""
