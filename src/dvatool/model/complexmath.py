"""Complex arithmetic on per-design arrays, faster than numpy's general complex paths.

The batched receptance evaluates 1 / z and re + j im many times per design; these helpers avoid
numpy's slower complex division and the temporaries of ``re + 1j * im``.
"""

from __future__ import annotations

import numpy as np


def reciprocal(z: np.ndarray) -> np.ndarray:
    """1 / z for a complex array, as conj(z) / |z|^2 (numpy's complex division is several
    times slower; the magnitudes here are far from over- or underflow)."""
    if np.ndim(z) == 0:
        return 1.0 / z
    return reciprocal_of_parts(z.real, z.imag)


def reciprocal_of_parts(re: np.ndarray, im: np.ndarray) -> np.ndarray:
    """1 / (re + j im) from the real and imaginary parts."""
    scale = 1.0 / (re * re + im * im)
    return complex_of_parts(re * scale, -(im * scale))


def complex_of_parts(re: np.ndarray | float, im: np.ndarray | float) -> np.ndarray:
    """re + j im without the temporaries of ``re + 1j * im``."""
    shape = np.broadcast_shapes(np.shape(re), np.shape(im))
    out = np.empty(shape, dtype=complex)
    out.real = re
    out.imag = im
    return out
