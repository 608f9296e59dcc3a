"""Measured receptances: the ``[[measurements]]`` section, CSV and UFF58 readers, quantities.

A measurement is a driving-point frequency response of the wheelset at one station, without or
with absorbers fitted (docs/measurements.md). Everything is turned into the rotational
receptance H [rad/(N m)] on reading; the rolling-direction receptance is r² H [m/N].
"""
