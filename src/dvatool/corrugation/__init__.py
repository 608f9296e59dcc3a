"""Corrugation growth: track, contact, creep and the linear growth model (physics.md §4, §4a).

Modules: :mod:`~dvatool.corrugation.track` (vertical and longitudinal rail receptances),
:mod:`~dvatool.wheelrail.contact` (Hertz), :mod:`~dvatool.wheelrail.creep` (creep laws and
their derivatives), :mod:`~dvatool.corrugation.growth` (seed Eqs. 12-16, grinding intervals).
"""
