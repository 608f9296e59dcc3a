"""Writes the synthetic low-rail roughness of docs/diagnose.md ("From a measured roughness").

Not a measurement: broadband roughness (PSD falling as 1 / nu^2 above 1 / m, 3 um RMS), a
rutting corrugation of 0.1676 m and 20 um amplitude whose wavelength wanders slightly (the
growth peak of ``dvatool corrugation configs/metro_curve.toml`` at 10 m/s), its second harmonic
(4 um) and a 5 um corrugation at 0.0665 m (the metro wheelset's antisymmetric bending mode 2 at
10 m/s). 24 m at 2 mm spacing; SI (m). Run: ``python examples/roughness/make_synthetic.py``.
"""

from pathlib import Path

import numpy as np

HERE = Path(__file__).parent
rng = np.random.default_rng(1)
dx = 2e-3
x = np.arange(0.0, 24.0, dx)
nu = np.fft.rfftfreq(x.size, dx)
h = np.zeros_like(nu)
h[1:] = 1.0 / np.maximum(nu[1:], 1.0)
b = np.fft.irfft(np.fft.rfft(rng.standard_normal(x.size)) * h, x.size)
b *= 3e-6 / b.std()
wander = np.cumsum(rng.standard_normal(x.size)) * 0.003
r = (
    b
    + 20e-6 * np.sin(2 * np.pi * x / 0.1676 + wander)
    + 4e-6 * np.sin(4 * np.pi * x / 0.1676 + 2 * wander)
    + 5e-6 * np.sin(2 * np.pi * x / 0.0665)
)
with open(HERE / "metro_low_rail.csv", "w") as f:
    f.write(
        "# synthetic low-rail roughness (not a measurement): examples/roughness/"
        "make_synthetic.py\n# distance along the rail [m], roughness (vertical profile) [m]\n"
        "distance_m,roughness_m\n"
    )
    f.writelines(f"{xi:.3f},{ri:.4e}\n" for xi, ri in zip(x, r, strict=True))
