"""``dvatool identify``: host modes and fitted absorbers from driving-point measurements.

:mod:`~dvatool.identify.fit` holds the physics (modal least squares with residual terms, the
absorber coupled to the identified host, uncertainties from the Jacobian);
:mod:`~dvatool.identify.run` wires a config to it (docs/measurements.md).
"""
