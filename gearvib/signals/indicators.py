"""All condition indicators of one signal in one call: ``indicators(signal, fs, rpm, teeth)``.

The gear analysed is the *cracked* one: by default the gear of ``teeth``
teeth on the shaft whose speed is ``rpm`` [rpm]; with ``cracked="mate"``
the mating gear (``teeth_mate`` teeth, speed ``rpm · teeth / teeth_mate``).
Its shaft gives the TSA, the regular/residual/difference signals and the
rotation frequency of the envelope-spectrum SNR. The mesh frequency is
``f_m = teeth · rpm / 60`` [Hz] (550 Hz for 66 teeth at 500 rpm).

Keys of the returned dict (:data:`INDICATOR_NAMES`, snake_case; [-] unless
stated) and where each is computed:

========================= ===============================================
raw signal                ``rms`` [m/s²], ``peak`` [m/s²],
                          ``peak_to_peak`` [m/s²], ``crest_factor``,
                          ``skewness``, ``kurtosis`` (plain, 3 Gaussian)
TSA                       ``fm0`` (literature), ``fm0_matlab``,
                          ``sideband_index`` [m/s²],
                          ``sideband_level_factor``, ``energy_operator``
difference signal         ``fm4``, ``m6a``, ``m8a``, ``energy_ratio``
residual signal           ``na4``, ``na4_star`` (NaN without baseline)
TSA band envelope         ``nb4``
raw signal, STFT          ``sk_max``, ``sk_max_frequency`` [Hz]
raw signal, kurtogram     ``kurtogram_kurtosis``, ``kurtogram_center`` [Hz],
                          ``kurtogram_bandwidth`` [Hz]
squared envelope          ``envelope_snr`` [dB] at the cracked gear's
                          rotation frequency and harmonics
non-synchronous part      ``impulse_ratio``, ``moors_kurtosis``
                          (robust impulsiveness of the non-cyclic P_i:
                          cyclic parts of both shafts removed when
                          ``teeth_mate`` is given)
========================= ===============================================
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from gearvib.errors import ParameterError, check_choice
from gearvib.signals import gear_indicators as gi
from gearvib.signals import statistics as st
from gearvib.signals._validate import check_fs, check_signal, check_teeth
from gearvib.signals.envelope import resolve_band
from gearvib.signals.impulsiveness import impulse_ratio, moors_kurtosis
from gearvib.signals.kurtogram import fast_kurtogram, spectral_kurtosis
from gearvib.signals.snr import envelope_snr
from gearvib.signals.tsa import (
    angle_resample,
    band_envelope,
    check_rpm,
    difference_signal,
    nonsynchronous,
    regular_signal,
    residual_signal,
)

INDICATOR_NAMES: tuple[str, ...] = (
    "rms", "peak", "peak_to_peak", "crest_factor", "skewness", "kurtosis",
    "fm0", "fm0_matlab", "fm4", "m6a", "m8a", "na4", "na4_star", "nb4",
    "energy_ratio", "sideband_index", "sideband_level_factor", "energy_operator",
    "sk_max", "sk_max_frequency", "kurtogram_kurtosis", "kurtogram_center",
    "kurtogram_bandwidth", "envelope_snr", "impulse_ratio", "moors_kurtosis",
)


def mesh_frequency(rpm: float, teeth: int) -> float:
    """Mesh frequency [Hz] of a gear of ``teeth`` teeth turning at ``rpm`` [rpm]."""
    return float(rpm) / 60.0 * int(teeth)


def cracked_gear(rpm: float, teeth: int, teeth_mate: int | None = None,
                 cracked: str = "gear") -> tuple[float, int]:
    """Speed [rpm] and teeth of the cracked gear (``"gear"`` or its ``"mate"``)."""
    check_choice("cracked", cracked, ("gear", "mate"))
    if cracked == "gear":
        return float(rpm), int(teeth)
    if teeth_mate is None:
        raise ParameterError("teeth_mate", None, "is needed when cracked='mate'")
    tm = check_teeth("teeth_mate", teeth_mate)
    return float(rpm) * int(teeth) / tm, tm


def minimum_record_length(rpm: float, teeth: int, teeth_mate: int | None = None,
                          cracked: str = "gear", min_revolutions: int = 2) -> float:
    """Shortest record [s] :func:`indicators` accepts (a strict lower bound).

    Three needs, the largest wins (f_c: rotation frequency [Hz] of the cracked
    gear's shaft, f_o: of the other shaft):

    * the TSA averages ``min_revolutions`` whole revolutions: ``T >= m / f_c``;
    * the envelope-spectrum SNR separates the harmonics of f_c with a search
      half-width ``tol = df`` and bins ``df = 1 / T``: ``f_c / 2 > 2 df``, i.e.
      ``T > 4 / f_c`` (0.48 s at 500 rpm on 66 teeth; :func:`envelope_snr`);
    * the non-synchronous part removes one revolution of the other shaft:
      ``T >= 1 / f_o`` (only with ``teeth_mate``).
    """
    rpm_c, _ = cracked_gear(rpm, teeth, teeth_mate, cracked)
    f_c = rpm_c / 60.0
    need = max(min_revolutions / f_c, 4.0 / f_c)
    if teeth_mate is not None:
        f_o = (rpm * teeth / teeth_mate if cracked == "gear" else rpm) / 60.0
        need = max(need, 1.0 / f_o)
    return float(need)


def indicators(signal: Any, fs: float, rpm: float, teeth: int, *,
               teeth_mate: int | None = None, cracked: str = "gear",
               band: Any = None, harmonics: int | None = None, sidebands: int = 1,
               shaft_orders: int = 1, baseline_variance: float | None = None,
               na4_previous: Sequence[Any] = (), nb4_previous: Sequence[Any] = (),
               sk_nperseg: int = 256, kurtogram_nlevel: int | None = None,
               snr_harmonics: int = 5, min_revolutions: int = 2) -> dict[str, float]:
    """Every indicator of :data:`INDICATOR_NAMES` for one signal; see the module docstring.

    Parameters
    ----------
    signal : array
        Acceleration [m/s²] sampled at ``fs`` [Hz].
    rpm : float
        Speed [rpm] of the shaft carrying the gear of ``teeth`` teeth.
    teeth : int
        Teeth of that gear; ``teeth_mate`` those of the mating gear.
    cracked : {"gear", "mate"}
        Which of the two gears carries the crack (is analysed).
    band : (low, high), optional
        Envelope band [Hz]; default ``[f_m/2, 3 f_m/2]``.
    harmonics : int, optional
        Mesh harmonics in FM0 (default: all below the TSA Nyquist order).
    sidebands, shaft_orders : int
        What the regular signal keeps (see :mod:`gearvib.signals.tsa`).
    baseline_variance : float, optional
        Healthy residual variance [(m/s²)²] for NA4*.
    na4_previous, nb4_previous : sequences of arrays
        Residual signals / band envelopes of the earlier records (NA4, NB4).
    """
    x = check_signal(signal)
    fs = check_fs(fs)
    if np.ndim(rpm) != 0:
        raise ParameterError("rpm", f"array of shape {np.shape(rpm)}",
                             "must be one number [rpm] here (tsa() takes a per-sample speed)")
    check_rpm(rpm, x)
    teeth = check_teeth("teeth", teeth)
    if teeth_mate is not None:
        check_teeth("teeth_mate", teeth_mate)
    if float(np.ptp(x)) == 0.0:
        raise ParameterError("signal", f"constant ({x[0]:g} in every sample)",
                             "must vary: a constant record has no vibration to analyse")
    t_min = minimum_record_length(float(rpm), teeth, teeth_mate, cracked, min_revolutions)
    if not x.size / fs > t_min:
        raise ParameterError(
            "signal", f"{x.size / fs:.4g} s ({x.size} samples at {fs:g} Hz)",
            f"must be longer than {t_min:.4g} s at {float(rpm):g} rpm (4 revolutions of the "
            "cracked gear's shaft for the envelope-spectrum SNR, 2 for the TSA)")
    fm = mesh_frequency(float(rpm), teeth)
    b = resolve_band(fs, band, fm)
    rpm_c, z = cracked_gear(float(rpm), teeth, teeth_mate, cracked)
    y, f_c = angle_resample(x, fs, np.asarray(rpm_c, dtype=float),
                            min_revolutions=min_revolutions)
    rev = y.mean(axis=0)
    reg = regular_signal(rev, z, sidebands=sidebands, shaft_orders=shaft_orders)
    d = rev - rev.mean() - reg
    r = residual_signal(rev, z, shaft_orders=shaft_orders)
    s = band_envelope(rev, z)
    rpm_other = None
    if teeth_mate is not None:
        rpm_other = float(rpm) * teeth / int(teeth_mate) if cracked == "gear" else float(rpm)
    nonsync = nonsynchronous(x, fs, rpm_c, other_rpm=rpm_other, min_revolutions=1)
    sk = spectral_kurtosis(x, fs, nperseg=min(sk_nperseg, x.size // 2))
    kg = fast_kurtogram(x, fs, kurtogram_nlevel)
    out = {
        "rms": st.rms(x),
        "peak": st.peak(x),
        "peak_to_peak": st.peak_to_peak(x),
        "crest_factor": st.crest_factor(x),
        "skewness": st.skewness(x),
        "kurtosis": st.kurtosis(x),
        "fm0": gi.fm0(rev, z, harmonics),
        "fm0_matlab": gi.fm0_matlab(rev, z, harmonics),
        "fm4": gi.fm4(d),
        "m6a": gi.m6a(d),
        "m8a": gi.m8a(d),
        "na4": gi.na4(r, na4_previous),
        "na4_star": (gi.na4_star(r, baseline_variance) if baseline_variance is not None
                     else float("nan")),
        "nb4": gi.nb4(s, nb4_previous),
        "energy_ratio": gi.energy_ratio(d, reg),
        "sideband_index": gi.sideband_index(rev, z),
        "sideband_level_factor": gi.sideband_level_factor(rev, z),
        "energy_operator": gi.energy_operator(rev),
        "sk_max": sk.max,
        "sk_max_frequency": sk.best_frequency,
        "kurtogram_kurtosis": kg.best_kurtosis,
        "kurtogram_center": kg.best_center,
        "kurtogram_bandwidth": kg.best_bandwidth,
        "envelope_snr": envelope_snr(x, fs, f_c, band=b, harmonics=snr_harmonics),
        "impulse_ratio": impulse_ratio(nonsync),
        "moors_kurtosis": moors_kurtosis(nonsync),
    }
    return {k: float(out[k]) for k in INDICATOR_NAMES}


def difference_and_residual(signal: Any, fs: float, rpm: float, teeth: int, **kw: Any
                            ) -> dict[str, np.ndarray]:
    """The TSA revolution and its regular, difference and residual signals [m/s²]."""
    from gearvib.signals.tsa import tsa

    res = tsa(signal, fs, rpm, **kw)
    rev = res.signal
    return {
        "tsa": rev,
        "regular": regular_signal(rev, teeth),
        "difference": difference_signal(rev, teeth),
        "residual": residual_signal(rev, teeth),
    }
