# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Gearbox without grinding forces (paper §4.2, Figures 11-12)
#
# 500 rpm at the input shaft, tooth crack δ = 30 % on the 66-tooth input gear, eccentricity
# 1 µm; node 4, y. The mesh frequency is Z·f_rot = 66 × 8.33 Hz = 550 Hz. The paper's
# T_crack = 0.87 s / F_f = 1.1 Hz do not follow from its gear data: the crack repeats once
# per revolution of the cracked gear, 0.12 s here (docs/model.md).

# %%
import os

import matplotlib.pyplot as plt

from gearvib.model import GearboxParams, natural_frequencies, simulate
from gearvib.signals import amplitude_spectrum, envelope_spectrum, envelope_stft

QUICK = os.environ.get("GEARVIB_NOTEBOOK_QUICK") == "1"
params = GearboxParams()
resp = simulate(params, rpm=500, duration=1.0 if QUICK else 2.0, fs=20000, crack=0.30,
                eccentricity=1e-6)
sig = resp.to_signal_set()
x = sig.channel("node4_y")
fm = 500 / 60 * params.input_gear.teeth
print(f"mesh frequency {fm:.1f} Hz")
natural_frequencies(params).frequencies[:8]

# %%
fig, ax = plt.subplots(figsize=(9, 3))
ax.plot(sig.time, x, lw=0.5)
ax.set(xlabel="time [s]", ylabel="node4_y [m/s²]", title="Figure 11a: time series, δ = 30 %")

# %%
spec = amplitude_spectrum(x, sig.fs)
ax = spec.plot(fmax=2500)
for k in (1, 2, 3, 4):
    ax.axvline(k * fm, color="r", lw=0.5, ls=":")
ax.set_title("Figure 12: spectrum, mesh harmonics (red) and sidebands at ± f_rot")

# %%
ax = amplitude_spectrum(x, sig.fs).plot(fmax=650)
ax.set_xlim(450, 650)
ax.set_title("Sidebands around Gmf = 550 Hz, spaced by the input-shaft rate 8.33 Hz")

# %%
ax = envelope_stft(x, sig.fs, mesh_frequency=fm).plot()
ax.set_title("Figure 11b: STFT of the envelope (band around Gmf)")

# %%
ax = envelope_spectrum(x, sig.fs, mesh_frequency=fm).plot(fmax=60)
ax.set_title("Envelope spectrum: the cracked gear's 8.33 Hz and harmonics")
