"""Figures of a run's sensor readings (:mod:`contactmech.dynamics.sensors`): each
force/torque sensor's force components against time, each tactile row as an image of its
cells against time.

Call :func:`contactmech.cli._common.use_agg_backend` (or choose a backend) before importing
this module in scripts that write files only.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from contactmech.dynamics.sensors import ForceTorqueSensor, Sensor

__all__ = ["plot_sensor_readings"]


def plot_sensor_readings(
    times: np.ndarray,
    sensors: Sequence[Sensor],
    readings: Mapping[str, np.ndarray],
    title: str = "",
) -> Figure:
    """One panel per sensor: readings ``(steps, 3)`` or ``(steps, taxels)`` of ``sensors``
    (by name in ``readings``) over the steps of a run of sample times ``times`` ``(steps +
    1,)`` (each reading drawn at the end of its step). Force/torque: ``f_x``, ``f_y`` (N);
    tactile: the cells (N) as an image, cell 1 at the bottom."""
    fig, axes = plt.subplots(1, max(1, len(sensors)), figsize=(5.0 * max(1, len(sensors)), 3.5),
                             squeeze=False)  # fmt: skip
    t = np.asarray(times)[1:]
    for ax, sensor in zip(axes[0], sensors, strict=False):
        values = readings[sensor.name]
        if isinstance(sensor, ForceTorqueSensor):
            ax.plot(t, values[:, 0], lw=0.8, label="$f_x$")
            ax.plot(t, values[:, 1], lw=0.8, label="$f_y$")
            ax.set(ylabel=f"force ({sensor.frame.value} frame, N)")
            ax.legend(fontsize=8)
        else:
            end = float(t[-1]) if len(t) else 1.0
            image = ax.imshow(values.T, aspect="auto", origin="lower", interpolation="nearest",
                              extent=(0.0, end, 0.5, sensor.taxels + 0.5))  # fmt: skip
            fig.colorbar(image, ax=ax, label="N per cell")
            ax.set(ylabel="cell")
        ax.set(xlabel="t (s)", title=f"{sensor.name} on {sensor.target}")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig
