"""The result of a gearbox simulation, with channel access, export and plots."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gearvib.errors import ParameterError
from gearvib.io import SignalSet


@dataclass(frozen=True)
class GearboxResponse:
    """Displacements and accelerations of every DOF of one run.

    Attributes
    ----------
    time : ndarray (n,)
        Sample times [s], starting at 0 (settling span dropped).
    fs : float
        Sampling frequency [Hz].
    displacement : ndarray (n, n_dof)
        x, y [m] and θz [rad] of every node (rigid-body rotation removed).
    acceleration : ndarray (n, n_dof)
        [m/s², rad/s²]; measurement noise included when it was requested.
    mesh_stiffness : ndarray (n,)
        Mesh stiffness k(t) [N/m] used at each sample (Eqs. 8-10).
    labels : tuple[str, ...]
        Channel name of each DOF column, ``node{N}_{x|y|theta}``.
    info : dict
        Derived quantities: rotation and mesh frequencies [Hz], contact ratio,
        radii [m], torques [N·m], node positions [m], gear nodes, wall time [s].
    meta : dict
        Provenance (:func:`gearvib.io.provenance`): parameters, seed, version.

    Examples
    --------
    >>> from gearvib.model.params import GearboxParams, MeshParams, SolverParams
    >>> from gearvib.model.simulate import simulate
    >>> p = GearboxParams(mesh=MeshParams(stiffness_model="square"),
    ...                   solver=SolverParams(settle_time=0.01))
    >>> r = simulate(p, duration=0.02, fs=20000.0)
    >>> r.labels[9], r.channel("node4_x").shape, r.fs
    ('node4_x', (400,), 20000.0)
    """

    time: np.ndarray
    fs: float
    displacement: np.ndarray
    acceleration: np.ndarray
    mesh_stiffness: np.ndarray
    labels: tuple[str, ...]
    info: dict[str, Any] = field(default_factory=dict)
    meta: dict[str, Any] = field(default_factory=dict)

    def _column(self, name: str) -> int:
        if name not in self.labels:
            raise ParameterError("channel", name, "must be one of " + ", ".join(self.labels))
        return self.labels.index(name)

    def channel(self, name: str, quantity: str = "acceleration") -> np.ndarray:
        """One channel's samples: ``quantity`` 'acceleration' [m/s²] or 'displacement' [m]."""
        col = self._column(name)
        if quantity == "acceleration":
            return self.acceleration[:, col]
        if quantity == "displacement":
            return self.displacement[:, col]
        raise ParameterError("quantity", quantity, "must be 'acceleration' or 'displacement'")

    def to_signal_set(self, channels: list[str] | tuple[str, ...] | None = None) -> SignalSet:
        """The accelerations as a :class:`gearvib.io.SignalSet` (the signals contract)."""
        names = list(self.labels) if channels is None else list(channels)
        for n in names:
            self._column(n)
        chans = {n: np.ascontiguousarray(self.acceleration[:, self._column(n)]) for n in names}
        return SignalSet(time=self.time, fs=self.fs, channels=chans, meta=self.meta)

    def save(self, path: str | os.PathLike[str],
             channels: list[str] | tuple[str, ...] | None = None) -> Path:
        """Write the accelerations as ``.npz``/``.csv``/``.mat`` (by suffix), atomically."""
        return self.to_signal_set(channels).save(path)

    def summary(self, channels: list[str] | tuple[str, ...] | None = None) -> dict[str, Any]:
        """Plain-value summary: frequencies, sizes and the RMS of each channel.

        ``rms_m_s2`` holds the lateral channels (``node{N}_x|y``) [m/s²],
        ``rms_rad_s2`` the torsional ones (``node{N}_theta``) [rad/s²].
        """
        names = list(self.labels) if channels is None else list(channels)
        rms = {n: float(np.sqrt(np.mean(self.channel(n) ** 2))) for n in names}
        return {
            "duration_s": float(self.time.size / self.fs),
            "fs_hz": float(self.fs),
            "n_samples": int(self.time.size),
            **{k: v for k, v in self.info.items() if k != "node_z_m"},
            "rms_m_s2": {n: v for n, v in rms.items() if not n.endswith("_theta")},
            "rms_rad_s2": {n: v for n, v in rms.items() if n.endswith("_theta")},
        }

    def plot(self, channel: str = "node4_y", kind: str = "time", ax=None,
             quantity: str = "acceleration"):
        """Plot one channel: ``kind`` 'time' (series) or 'spectrum' (amplitude, Hz).

        Returns the matplotlib Axes.
        """
        import matplotlib.pyplot as plt

        x = self.channel(channel, quantity)
        unit = "m/s²" if quantity == "acceleration" else "m"
        if channel.endswith("theta"):
            unit = "rad/s²" if quantity == "acceleration" else "rad"
        if ax is None:
            _, ax = plt.subplots(figsize=(8, 3))
        if kind == "time":
            ax.plot(self.time, x, lw=0.6)
            ax.set_xlabel("time [s]")
            ax.set_ylabel(f"{channel} [{unit}]")
        elif kind == "spectrum":
            n = x.size
            amp = 2.0 * np.abs(np.fft.rfft((x - x.mean()) * np.hanning(n))) / (0.5 * n)
            f = np.fft.rfftfreq(n, 1.0 / self.fs)
            ax.semilogy(f, amp + 1e-300, lw=0.6)
            gmf = self.info.get("mesh_frequency_hz")
            if gmf:
                for h in range(1, 6):
                    ax.axvline(h * gmf, color="0.7", lw=0.5, ls="--")
            ax.set_xlabel("frequency [Hz]")
            ax.set_ylabel(f"|{channel}| [{unit}]")
        else:
            raise ParameterError("kind", kind, "must be 'time' or 'spectrum'")
        ax.set_title(channel)
        return ax
