"""Spectral kurtosis and Antoni's fast kurtogram (best band for demodulation).

**Spectral kurtosis** (Antoni 2006, MSSP 20, 282–307), STFT estimator
over ``K`` frames ``X_k(f)``:

.. math::

    \\widehat{SK}(f) = \\frac{K+1}{K}\\,
      \\frac{\\langle |X_k(f)|^4 \\rangle}{\\langle |X_k(f)|^2 \\rangle^2} - 2 .

For Gaussian noise ``|X_k|²`` are i.i.d. exponential; then
``E[⟨|X|⁴⟩/⟨|X|²⟩²] = 2K/(K+1)`` exactly (the normalised ``|X_k|²`` are
Dirichlet(1,…,1)), so the factor ``(K+1)/K`` makes the Gaussian null
exactly 0 in mean, with variance ≈ ``4/K`` for non-overlapping frames.
Transients in a band raise SK there. DC and Nyquist bins (real-valued)
are returned as NaN.

**Fast kurtogram** (Antoni 2007, MSSP 21, 108–124): the (frequency,
bandwidth) plane is tiled by the 1/3-binary tree of bands — level ``k``
splits ``[0, fs/2]`` into ``2^k`` bands, the intermediate levels
``k + log2(3) − 1`` into ``3·2^(k−1)`` — and each band gets the kurtosis
of its complex envelope ``c``: ``K = (n+1)/n · ⟨|c|⁴⟩/⟨|c|²⟩² − 2``
(same Gaussian-null correction, ``n`` samples). Difference from Antoni's
code: the bands are cut with brick-wall filters in the FFT domain (one
FFT, then one short inverse FFT per band, which is also the decimated
complex envelope) instead of his quasi-analytic FIR filter bank; the tree
and the statistic are his.

Both take an N-D array with the samples along ``axis`` (default -1); the
per-band values then carry the leading batch shape first, and the "best"
summaries are arrays of that shape.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gearvib.errors import ParameterError, check_int
from gearvib.signals import fft_backend
from gearvib.signals._batch import batched
from gearvib.signals._plotting import get_ax, save_figure
from gearvib.signals._validate import check_fs, check_signal
from gearvib.signals.spectrum import get_window

__all__ = ["Kurtogram", "SpectralKurtosis", "default_nlevel", "fast_kurtogram",
           "spectral_kurtosis"]


@dataclass(frozen=True)
class SpectralKurtosis:
    """Spectral kurtosis per frequency bin.

    Attributes: ``freqs`` [Hz], ``sk`` [-] of shape ``(..., n_freqs)`` (NaN
    at DC/Nyquist), ``n_frames`` (K), ``nperseg``, ``fs`` [Hz].

    Examples
    --------
    >>> import numpy as np
    >>> sk = spectral_kurtosis(np.random.default_rng(0).standard_normal(4096), 1000.0, 64)
    >>> sk.n_frames, sk.sk.shape
    (64, (33,))
    """

    freqs: np.ndarray
    sk: np.ndarray
    n_frames: int
    nperseg: int
    fs: float

    _BATCHED = ("sk",)

    @property
    def best_frequency(self) -> float | np.ndarray:
        """Frequency of the largest SK [Hz] (an array of the leading shape for a batch)."""
        if self.sk.ndim == 1:
            return float(self.freqs[int(np.nanargmax(self.sk))])
        return self.freqs[np.nanargmax(self.sk, axis=-1)]

    @property
    def max(self) -> float | np.ndarray:
        """Largest SK [-] (an array of the leading shape for a batch)."""
        if self.sk.ndim == 1:
            return float(np.nanmax(self.sk))
        return np.nanmax(self.sk, axis=-1)

    def plot(self, ax: Any = None):
        """SK [-] against frequency [Hz] (one signal)."""
        if self.sk.ndim != 1:
            raise ParameterError("sk", f"shape {self.sk.shape}",
                                 "plot() draws one signal's SK: index the batch first")
        ax = get_ax(ax)
        ax.plot(self.freqs, self.sk, lw=0.8)
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("spectral kurtosis [-]")
        ax.set_title(f"spectral kurtosis (K = {self.n_frames} frames of {self.nperseg})")
        return ax

    def savefig(self, path: str | os.PathLike[str], **kwargs: Any) -> Path:
        """Plot and write the figure atomically."""
        return save_figure(self.plot(**kwargs).figure, path)


@batched()
def spectral_kurtosis(x: Any, fs: float, nperseg: int = 256, noverlap: int | None = None,
                      window: str = "hann") -> SpectralKurtosis:
    """STFT spectral kurtosis of ``x`` [m/s²] sampled at ``fs`` [Hz] (see module docstring).

    Parameters
    ----------
    x : array_like
        Signal [m/s²]; N-D with the samples along ``axis``.
    fs : float
        Sampling frequency [Hz].
    nperseg : int
        Frame length [samples] (>= 8).
    noverlap : int, optional
        Overlap [samples]; default 0 (independent frames: Gaussian-null variance 4/K).
    window : str
        Window name.
    axis : int, keyword-only
        Signal axis (default -1).

    Returns
    -------
    SpectralKurtosis
        ``.sk`` [-] of shape ``(..., nperseg // 2 + 1)``, ``.freqs`` [Hz].

    References
    ----------
    Antoni (2006), Mech. Syst. Signal Process. 20, 282–307,
    doi:10.1016/j.ymssp.2004.09.001.

    Examples
    --------
    Gaussian noise: SK ≈ 0 (mean over the bins, K = 312 frames):

    >>> import numpy as np
    >>> x = np.random.default_rng(0).standard_normal(80_000)
    >>> sk = spectral_kurtosis(x, 20000.0, nperseg=256)
    >>> bool(abs(np.nanmean(sk.sk)) < 0.03)
    True
    """
    x = check_signal(x)
    fs = check_fs(fs)
    nperseg = check_int("nperseg", nperseg, 8, None)
    noverlap = 0 if noverlap is None else check_int("noverlap", noverlap, 0, nperseg - 1)
    hop = nperseg - noverlap
    if x.size < nperseg + hop:
        raise ParameterError("signal", f"{x.size} samples",
                             f"must hold at least two frames of nperseg = {nperseg} samples")
    k = 1 + (x.size - nperseg) // hop
    view = np.lib.stride_tricks.sliding_window_view(x - x.mean(), nperseg)[::hop][:k]
    P = np.abs(fft_backend.rfft(view * get_window(window, nperseg), axis=-1)) ** 2
    s2 = P.mean(axis=0)
    s4 = (P * P).mean(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        sk = (k + 1) / k * s4 / s2**2 - 2.0
    sk[0] = np.nan
    if nperseg % 2 == 0:
        sk[-1] = np.nan
    return SpectralKurtosis(np.arange(sk.size) * fs / nperseg, sk, int(k), nperseg, fs)


def _envelope_kurtosis(c: np.ndarray) -> np.ndarray:
    """Gaussian-null-corrected kurtosis of complex envelopes along the last axis."""
    n = c.shape[-1]
    p = np.abs(c) ** 2
    m2 = p.mean(axis=-1)
    m4 = (p * p).mean(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return (n + 1) / n * m4 / m2**2 - 2.0


@dataclass(frozen=True)
class Kurtogram:
    """Fast kurtogram: kurtosis of each band of the 1/3-binary tree (per signal of a batch).

    Examples
    --------
    >>> import numpy as np
    >>> kg = fast_kurtogram(np.random.default_rng(0).standard_normal(8192), 1000.0, 2)
    >>> kg.levels.round(3), [k.size for k in kg.kurtosis]
    (array([0.   , 1.   , 1.585, 2.   ]), [1, 2, 3, 4])

    Attributes
    ----------
    levels : ndarray
        Level of each row (0, 1, 1.585, 2, 2.585, …).
    kurtosis : list of ndarray
        Row ``i`` holds the kurtosis [-] of its ``n_bands[i]`` equal bands
        covering ``[0, fs/2]`` (shape ``(..., n_bands[i])`` for a batch).
    fs : float
        Sampling frequency [Hz].
    best_level, best_kurtosis, best_band : level, kurtosis [-], (low, high) [Hz]
        Floats for one signal; arrays of the leading shape for a batch.
    """

    levels: np.ndarray
    kurtosis: list[np.ndarray]
    fs: float
    best_level: float
    best_kurtosis: float
    best_band: tuple[float, float]
    n_samples: int = field(default=0)

    _BATCHED = ("kurtosis", "best_level", "best_kurtosis", "best_band")

    @property
    def best_center(self) -> float | np.ndarray:
        """Centre of the best band [Hz]."""
        return 0.5 * (self.best_band[0] + self.best_band[1])

    @property
    def best_bandwidth(self) -> float | np.ndarray:
        """Width of the best band [Hz]."""
        return self.best_band[1] - self.best_band[0]

    def matrix(self) -> np.ndarray:
        """The kurtogram as an image: rows = levels, columns = finest frequency cells."""
        if self.kurtosis[0].ndim != 1:
            raise ParameterError("kurtosis", f"shape {self.kurtosis[0].shape}",
                                 "matrix() and plot() need one signal: index the batch first")
        width = int(np.lcm.reduce([k.size for k in self.kurtosis]))
        return np.vstack([np.repeat(k, width // k.size) for k in self.kurtosis])

    def plot(self, ax: Any = None, cmap: str = "viridis"):
        """Kurtosis map: frequency [Hz] × level; the best band is marked."""
        ax = get_ax(ax)
        m = self.matrix()
        img = ax.imshow(m, aspect="auto", origin="upper", cmap=cmap,
                        extent=(0, self.fs / 2, len(self.levels) - 0.5, -0.5),
                        interpolation="nearest")
        ax.set_yticks(range(len(self.levels)), [f"{lv:.1f}" for lv in self.levels])
        ax.figure.colorbar(img, ax=ax, label="kurtosis of the complex envelope [-]")
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("level k")
        lo, hi = self.best_band
        ax.set_title(f"fast kurtogram: best band {lo:.0f}–{hi:.0f} Hz, "
                     f"K = {self.best_kurtosis:.2f} (level {self.best_level:.1f})")
        return ax

    def savefig(self, path: str | os.PathLike[str], **kwargs: Any) -> Path:
        """Plot and write the figure atomically."""
        return save_figure(self.plot(**kwargs).figure, path)


def default_nlevel(n: int, min_band_samples: int = 128, cap: int = 8) -> int:
    """Deepest level whose bands still hold ``min_band_samples`` envelope samples (<= cap).

    Parameters
    ----------
    n : int
        Signal length [samples].
    min_band_samples : int
        Fewest complex-envelope samples per band.
    cap : int
        Deepest level allowed.

    Returns
    -------
    int
        The level (>= 1).

    References
    ----------
    Antoni (2007), doi:10.1016/j.ymssp.2005.12.002.

    Examples
    --------
    1 s at 20 kHz: ``log2(20000 / 2 / 128) = 6.3``:

    >>> default_nlevel(20000)
    6
    """
    return int(max(1, min(cap, np.floor(np.log2(max(n / 2 / min_band_samples, 2))))))


@batched()
def fast_kurtogram(x: Any, fs: float, nlevel: int | None = None) -> Kurtogram:
    """Fast kurtogram of ``x`` [m/s²] sampled at ``fs`` [Hz] (Antoni 2007; module docstring).

    Parameters
    ----------
    x : array_like
        Signal [m/s²]; N-D with the samples along ``axis``.
    fs : float
        Sampling frequency [Hz].
    nlevel : int, optional
        Depth; default :func:`default_nlevel` (bands of >= 128 samples, at most 8).
    axis : int, keyword-only
        Signal axis (default -1).

    Returns
    -------
    Kurtogram
        The band kurtoses and the best band [Hz] (arrays of the leading
        shape for N-D input).

    References
    ----------
    Antoni (2007), Mech. Syst. Signal Process. 21, 108–124,
    doi:10.1016/j.ymssp.2005.12.002.

    Examples
    --------
    Bursts of a 3 kHz tone in noise: the best band holds 3 kHz.

    >>> import numpy as np
    >>> fs = 20000.0
    >>> t = np.arange(40_000) / fs
    >>> bursts = (np.mod(t, 0.1) < 0.005) * np.sin(2 * np.pi * 3000 * t)
    >>> x = 5 * bursts + np.random.default_rng(0).standard_normal(t.size)
    >>> kg = fast_kurtogram(x, fs)
    >>> lo, hi = kg.best_band
    >>> bool(lo <= 3000 <= hi and kg.best_kurtosis > 1)
    True
    """
    x = check_signal(x)
    fs = check_fs(fs)
    nlevel = default_nlevel(x.size) if nlevel is None else check_int("nlevel", nlevel, 1, 12)
    q = 3 * 2**nlevel
    n_use = (x.size // (2 * q)) * 2 * q
    if n_use < 2 * q * 8:
        raise ParameterError("nlevel", nlevel, f"too deep for {x.size} samples: bands need at "
                             f"least 8 samples (use nlevel <= {default_nlevel(x.size, 8)})")
    xs = x[:n_use] - x[:n_use].mean()
    half = n_use // 2
    X = fft_backend.rfft(xs)[:half]
    levels: list[float] = [0.0]
    counts: list[int] = [1]
    for k in range(1, nlevel + 1):
        levels.append(float(k))
        counts.append(2**k)
        if k < nlevel:
            levels.append(k + np.log2(3.0) - 1.0)
            counts.append(3 * 2 ** (k - 1))
    rows = []
    for nb in counts:
        c = fft_backend.ifft(X.reshape(nb, half // nb), axis=-1)
        rows.append(_envelope_kurtosis(c))
    best = (-np.inf, 0, 0)
    for i, row in enumerate(rows):
        j = int(np.nanargmax(row))
        if row[j] > best[0]:
            best = (float(row[j]), i, j)
    kbest, i, j = best
    bw = fs / 2 / counts[i]
    return Kurtogram(np.array(levels), rows, fs, levels[i], kbest, (j * bw, (j + 1) * bw), n_use)
