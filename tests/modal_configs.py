"""Synthetic modal configs of any size for the scaling tests and benchmarks.

The bench wheelset of ``configs/ltn_inrets_bench.toml`` (rigid body, 234.49 Hz, 462.96 Hz at
wheel_left / gear / wheel_right, absorbers A1 on mode 1 and A2 on mode 2) with ``n_modes - 3``
further torsion modes added above 1 kHz: frequencies 1000 Hz x 1.03^i, damping 0.5 %, modal
inertias falling like 1/f (a continuous shaft's higher modes), shapes alternating in sign.
Not a physical wheelset: a host whose extra modes are far above the absorbers' band, as in a
fine FE model reduced to modes.
"""

from __future__ import annotations

BENCH_MODES = (
    (0.0, 0.0, 0.0766787, (1.0, 1.0, 1.0)),
    (234.490, 0.005, 0.0568672, (1.0, 0.0, -1.0)),
    (462.960, 0.005, 0.0264598, (0.346731, -1.0, 0.346731)),
)

TAIL = """
[[absorbers]]
name = "A1"
mode = 1
station = "wheel_left"
inertia_ratio = 0.036
method = "den-hartog"

[[absorbers]]
name = "A2"
mode = 2
station = "wheel_left"
inertia_ratio = 0.027
method = "den-hartog"

[sensitivity]
threshold_db = 15.0

[sensitivity.scatter]
frequency = { normal = 0.02 }
stiffness = { uniform = 0.1 }
damping = { uniform = 0.2 }
"""


def modal_config_text(n_modes: int) -> str:
    """TOML text of the bench wheelset with ``n_modes`` >= 3 modes (rigid body included)."""
    if n_modes < 3:
        raise ValueError("n_modes must be >= 3 (the bench's rigid body and two torsion modes)")
    modes = list(BENCH_MODES)
    for i in range(n_modes - 3):
        f = 1000.0 * 1.03**i
        s = (-1.0) ** i
        shape = (s * 0.6, -s * 0.3 * ((i % 5) / 4.0 - 0.5), s * 0.5 * (1 if i % 2 else -1))
        modes.append((f, 0.005, 0.02 * 1000.0 / f, shape))
    lines = [
        f'name = "synthetic {n_modes}-mode bench"',
        "",
        "[wheelset]",
        "rolling_radius = 0.115",
        'response_station = "wheel_left"',
    ]
    for f, z, mu, (a, b, c) in modes:
        lines += [
            "",
            "[[wheelset.modes]]",
            f"frequency = {f!r}",
            f"damping_ratio = {z!r}",
            f"modal_inertia = {mu!r}",
            f"shape = {{ wheel_left = {a!r}, gear = {b!r}, wheel_right = {c!r} }}",
        ]
    return "\n".join(lines) + "\n" + TAIL


def write_modal_config(path, n_modes: int):
    """Write :func:`modal_config_text` to ``path`` and return it."""
    from pathlib import Path

    path = Path(path)
    path.write_text(modal_config_text(n_modes))
    return path
