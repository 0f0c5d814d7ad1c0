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
# # Mill forces, load profiles and drop heights (paper Figures 7-10)
#
# The embedded DEM engine (`gearvib.mill`) on the paper's drum (D = 0.8 m, L = 0.4 m,
# steel balls, linear spring-dashpot with Coulomb friction, Table 5). Our numbers sit beside
# the paper's; `docs/mill.md` says where and why they differ (liner, damping from e = 0.75,
# definitions of H_f and CAF).
#
# `GEARVIB_NOTEBOOK_QUICK=1` (the test suite) runs short records and skips the 30 mm
# charge (2560 balls); the published notebook runs 2 s records after the default settling
# and warm-up.

# %%
import os

import matplotlib.pyplot as plt
import pandas as pd

from gearvib.mill import MillScene, RunSettings, run_mill

QUICK = os.environ.get("GEARVIB_NOTEBOOK_QUICK") == "1"
SETTINGS = (RunSettings(duration=0.3, settle_time=0.1, warmup=0.2) if QUICK
            else RunSettings(duration=2.0))


def run(fill=0.30, speed=0.6, ball_diameter=0.05, seed=0):
    """One DEM run at an operating point (F_r [-], N_r [C_s], D_b [m])."""
    scene = MillScene.from_operating_point(fill=fill, speed=speed, ball_diameter=ball_diameter)
    return run_mill(scene, RunSettings(**{**SETTINGS.__dict__, "seed": seed}))


# %% [markdown]
# ## Figure 7 - contact forces for three filling rates (N_r = 0.3 C_s, D_b = 50 mm)
#
# The paper reports CAF = 496.5 N, 1772.5 N and 5145.8 N for F_r = 15 %, 25 %, 35 %.

# %%
paper_caf = {0.15: 496.5, 0.25: 1772.5, 0.35: 5145.8}
fig7 = {fr: run(fill=fr, speed=0.3) for fr in paper_caf}
fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
for ax, (fr, res) in zip(axes, fig7.items(), strict=True):
    res.plot_forces(ax=ax)
    ax.set_title(f"F_r = {fr:.0%}: CAF = {res.caf:.0f} N (paper {paper_caf[fr]} N)")
fig.tight_layout()
pd.DataFrame({"F_r": list(paper_caf), "CAF paper [N]": list(paper_caf.values()),
              "CAF gearvib [N]": [r.caf for r in fig7.values()],
              "charge weight [N]": [r.summary()["charge_weight"] for r in fig7.values()]})

# %% [markdown]
# ## Figures 8-10 - load profiles and maximum drop height H_f
#
# Paper: H_f = 0.6262 m (F_r 15 %), 0.8943 m (F_r 35 %), 0.6366 m (0.6 C_s), 0.7351 m
# (0.9 C_s), 0.6911 m (D_b 60 mm), 0.5966 m (D_b 120 mm).

# %%
cases = {
    "Fig 8: F_r 5 %": dict(fill=0.05), "Fig 8: F_r 15 %": dict(fill=0.15),
    "Fig 8: F_r 25 %": dict(fill=0.25), "Fig 8: F_r 35 %": dict(fill=0.35),
    "Fig 9: 0.3 C_s": dict(speed=0.3), "Fig 9: 0.6 C_s": dict(speed=0.6),
    "Fig 9: 0.7 C_s": dict(speed=0.7), "Fig 9: 0.9 C_s": dict(speed=0.9),
    "Fig 10: D_b 30 mm": dict(ball_diameter=0.03), "Fig 10: D_b 60 mm": dict(ball_diameter=0.06),
    "Fig 10: D_b 90 mm": dict(ball_diameter=0.09), "Fig 10: D_b 120 mm": dict(ball_diameter=0.12),
}
if QUICK:
    cases.pop("Fig 10: D_b 30 mm")
paper_hf = {"Fig 8: F_r 15 %": 0.6262, "Fig 8: F_r 35 %": 0.8943, "Fig 9: 0.6 C_s": 0.6366,
            "Fig 9: 0.9 C_s": 0.7351, "Fig 10: D_b 60 mm": 0.6911, "Fig 10: D_b 120 mm": 0.5966}
results = {name: run(**kw) for name, kw in cases.items()}
fig, axes = plt.subplots(3, 4, figsize=(16, 12))
for ax, (name, res) in zip(axes.flat, results.items(), strict=False):
    res.plot_load_profile(ax=ax)
    ax.set_title(f"{name}\nH_f = {res.drop_height:.3f} m")
fig.tight_layout()

# %%
pd.DataFrame([{"case": n, "balls": r.summary()["n_balls"], "H_f [m]": r.drop_height,
               "H_f paper [m]": paper_hf.get(n), "power [W]": r.power,
               "shoulder [deg]": r.shoulder_angle, "toe [deg]": r.toe_angle}
              for n, r in results.items()])
