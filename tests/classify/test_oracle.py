"""Oracle labels of synthetic signals with a known prevailing component (issue 11, acceptance 1).

Band energies quoted in the comments are hand computations from tests/classify/synth.py's
formulas (E = 2 × band power; white noise of sd σ: band power 0.22 σ²; crack: 0.0268 δ²;
impact: A² τ / 4 per impact), not the code's output.
"""

import math

import numpy as np
import pytest

from gearvib.classify import labels as lab
from gearvib.classify.oracle import (
    THRESHOLD_NAMES,
    OracleThresholds,
    hysteresis_mask,
    oracle_label,
    oracle_sensitivity,
    prepare,
)
from gearvib.errors import ParameterError

from .synth import FC, FM, FS, components, impacts, time_axis

CASES = {
    # Gaussian mill + noise, nothing else: E_Mn = 2·0.22·(0.09 + 0.09) = 0.079
    "M_n": dict(mill_sigma=0.3, noise_sigma=0.3),
    # 40 impacts of A = 5, τ = 5 ms: E_Pi ≈ 2·20·25·0.005/4 = 1.25 >> E_Mn ≈ 0.006
    "P_i": dict(mill_sigma=0.05, noise_sigma=0.1, impact_rate=20, impact_amp=5, tau=5e-3),
    # crack δ = 0.5: E_IDC = 2·0.0268·0.25 = 0.0134 >> E_Mn = 2·0.22·0.0025 = 0.0011
    "IDC": dict(delta=0.5, noise_sigma=0.05),
    # same crack under σ = 0.3 noise: E_IDC = 0.013 < E_Mn = 0.040, but its envelope line
    # 0.152·0.5 = 0.076 m/s² is ≈ 2.9 × the level 2.99 × (median noise bin ≈ 0.0087 m/s²)
    "M_n + IDC": dict(delta=0.5, noise_sigma=0.3),
    # 20 impacts A = 4, τ = 1 ms: E_Pi ≈ 2·10·16·0.001/4 = 0.08 > E_IDC = 0.026 (δ = 0.7)
    "IDC + P_i": dict(delta=0.7, noise_sigma=0.02, impact_rate=10, impact_amp=4),
    # three impacts of A = 5 under σ = 0.3: E_Pi ≈ 3·25·0.001/4 = 0.019 < E_Mn = 0.040, but
    # a peak near 5 m/s² against the level sqrt(0.040 ln(10^4/0.01)) = 0.74 m/s²
    "M_n + P_i": dict(noise_sigma=0.3, impact_times=[0.3, 1.0, 1.6], impact_amp=5),
    "M_n + IDC + P_i": dict(delta=0.5, noise_sigma=0.3, impact_times=[0.3, 1.0, 1.6],
                            impact_amp=5),
}


@pytest.mark.parametrize("expected", list(CASES))
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_known_prevailing_component(expected, seed):
    r = oracle_label(components(seed=seed, **CASES[expected]), FS, FC, FM)
    assert r.label == expected
    assert r.label in lab.ALL_LABELS


def test_band_energies_match_the_hand_computation():
    r = oracle_label(components(seed=4, mill_sigma=0.3, noise_sigma=0.3, delta=0.5), FS, FC, FM)
    assert r.energy["M_n"] == pytest.approx(2 * 0.22 * (0.09 + 0.09), rel=0.1)
    assert r.energy["IDC"] == pytest.approx(2 * 0.5**2 / 2 * FC * math.sqrt(math.pi) * 2 / FM,
                                            rel=0.05)
    assert r.energy["P_i"] == 0.0


def test_gaussian_mill_makes_no_impulsive_event_at_the_false_alarm_rate():
    # α_split = 0.01 per record (Bonferroni, conservative): among 60 Gaussian records the
    # number with an event is Binomial(60, <= 0.01): P(>= 4) < 0.003
    n_events = 0
    for seed in range(60):
        r = oracle_label(components(seed=100 + seed, mill_sigma=0.5, noise_sigma=0.1),
                         FS, FC, FM)
        n_events += r.impulsive_fraction > 0
    assert n_events <= 3


def test_split_puts_isolated_bursts_in_the_impulsive_part():
    # 6 bursts (A = 8, τ = 5 ms, 600 Hz: 64 Hz wide, inside the band) on a Gaussian mill of
    # σ = 0.1: the burst energy 6 · A² τ / 4 over 2 s, doubled for |z|², goes to P_i; the
    # Gaussian part keeps ≈ 2 · 0.22 · (0.1² + 0.1²), less the π/(2R) of the mill's share that
    # the median over R = 16 revolutions removes (step 0)
    c = components(seed=3, mill_sigma=0.1, noise_sigma=0.1)
    t = time_axis()
    times = np.array([0.1, 0.43, 0.71, 1.05, 1.38, 1.77])
    c["mill"] = c["mill"] + impacts(t, times, np.full(6, 8.0), tau=5e-3)
    del c["signal"]
    r = oracle_label(c, FS, FC, FM)
    assert r.energy["P_i"] == pytest.approx(6 * 64 * 0.005 / 4 / 2.0 * 2, rel=0.1)
    r_revs = int(2.0 * FC)
    e_gauss = 2 * 0.22 * (0.01 * (1 - np.pi / (2 * r_revs)) + 0.01)
    # (+ up to 20 %: the band-limited bursts' ringing below the hysteresis level stays there)
    assert e_gauss * 0.95 < r.energy["M_n"] < e_gauss * 1.2
    assert r.impulsive_fraction < 0.15


def test_cyclic_part_of_the_mill_joins_the_carrier():
    # a mill that also changes the mesh tone (amplitude 5 at f_m: band energy 25, periodic
    # with the shaft) on a faint Gaussian: without step 0 the tone would be a huge M_n; it
    # is not noise, so the crack (E_IDC = 0.0134 >> 2 · 0.22 · (0.05² + 0.05²)) prevails
    c = components(seed=5, delta=0.5, mill_sigma=0.05, noise_sigma=0.05)
    t = time_axis()
    c["mill"] = c["mill"] + 5.0 * np.cos(2 * np.pi * FM * t)
    del c["signal"]
    r = oracle_label(c, FS, FC, FM, other_rotation_frequency=FM / 59)
    assert r.label == "IDC"
    assert r.mill_cyclic_energy == pytest.approx(25.0, rel=0.01)
    assert r.energy["M_n"] == pytest.approx(2 * 0.22 * 0.005, rel=0.2)


def test_load_modulated_cyclic_impulses_in_the_mill_count_as_the_defect():
    # the mill's contribution holds the crack's impulses modulated by the load (one burst per
    # revolution at the same angle, amplitude 3 (1 + 0.5 sin(2π r / 7))): the median of
    # step 0 takes their typical amplitude, the rest recurs at one angle in most of the 16
    # revolutions (chance occupancy of an angle ≈ 0): cyclic, so IDC, not P_i
    c = components(seed=6, mill_sigma=0.05, noise_sigma=0.05)
    t = time_axis()
    r = np.arange(17)
    times = 0.03 + r / FC
    c["mill"] = c["mill"] + impacts(t, times, 3.0 * (1 + 0.5 * np.sin(2 * np.pi * r / 7)))
    del c["signal"]
    res = oracle_label(c, FS, FC, FM)
    assert res.cyclic_fraction > 0
    assert res.label == "IDC"
    # the same bursts at random times are non-cyclic impulsive noise
    c2 = components(seed=6, mill_sigma=0.05, noise_sigma=0.05)
    rng = np.random.default_rng(7)
    c2["mill"] = c2["mill"] + impacts(t, np.sort(rng.uniform(0, 2, 17)),
                                      3.0 * (1 + 0.5 * np.sin(2 * np.pi * r / 7)))
    del c2["signal"]
    res2 = oracle_label(c2, FS, FC, FM)
    assert res2.cyclic_fraction == 0 and res2.label == "P_i"


def test_cyclic_count_is_the_binomial_tail():
    from scipy.stats import binom

    th = OracleThresholds()
    k = th.cyclic_count(16, 0.05, 600)
    assert binom.sf(k - 1, 16, 0.05) <= 0.01 / 600 < binom.sf(k - 2, 16, 0.05)
    assert th.cyclic_count(16, 0.9, 600) == 17  # dense random events: no angle is cyclic


def test_hysteresis_mask_by_hand():
    env = np.array([0, 2, 5, 2, 0, 2, 2, 0, 3, 6, 0.0])
    m = hysteresis_mask(env, high=4, low=1)
    assert m.tolist() == [False, True, True, True, False, False, False, False, True, True, False]


def test_levels_are_the_stated_quantiles():
    th = OracleThresholds()
    n = 10_000
    # Rayleigh: P(|z| > k σ) = exp(-k²/2) = α/N
    assert math.exp(-th.split_level(n) ** 2 / 2) == pytest.approx(0.01 / n)
    assert math.exp(-th.hysteresis_level() ** 2 / 2) == pytest.approx(0.5)
    # in units of sqrt(E) = sqrt(2) σ: P = exp(-r²/E)
    assert math.exp(-th.impulse_level(n) ** 2) == pytest.approx(0.01 / n)
    # Rayleigh over its median: P(A > c m) = 2^(-c²) = α/H
    assert 2.0 ** (-th.defect_level(5) ** 2) == pytest.approx(0.01 / 5)
    assert th.scaled("split", 1.5).split_level(n) == pytest.approx(1.5 * th.split_level(n))


def test_dominance_ratio_moves_the_boundary():
    c = components(seed=0, **CASES["M_n + IDC"])  # E_IDC / E_Mn ≈ 0.34
    assert oracle_label(c, FS, FC, FM).dominant == "M_n"
    th = OracleThresholds().scaled("dominance", 0.25)
    assert oracle_label(c, FS, FC, FM, thresholds=th).dominant == "IDC"


def test_sensitivity_counts_changed_labels():
    inputs = [(name, prepare(components(seed=0, **kw), FS, FC, FM)) for name, kw in CASES.items()]
    res = oracle_sensitivity(inputs)
    ch = res.changes()
    assert set(ch["threshold"]) == set(THRESHOLD_NAMES)
    assert len(ch) == 2 * len(THRESHOLD_NAMES)
    assert (res.base == list(CASES)).all()
    for _, r in ch.iterrows():  # a lower visibility level never hides a component
        if r["factor"] < 1 and r["threshold"] in ("impulse", "defect"):
            comp = "P_i" if r["threshold"] == "impulse" else "IDC"
            for cid in r["changed"]:
                assert lab.has(res.scaled[(r["threshold"], 0.5)][cid], comp)
    # the defect level × 4 (2.99 -> 12 floor medians) hides the M_n + IDC crack (hand
    # estimate: line ≈ 2.9 × 2.99 medians) but not the IDC one (≈ 17 × 2.99 medians)
    res4 = oracle_sensitivity(inputs, factors=(4.0,))
    lab4 = res4.scaled[("defect", 4.0)]
    assert lab4["M_n + IDC"] == "M_n" and lab4["IDC"] == "IDC"
    for _, r in ch.iterrows():
        assert r["n_changed"] == len(r["changed"]) <= r["n_cases"]


def test_min_duration_is_the_shortest_accepted_record():
    from gearvib.classify.oracle import min_duration

    d = min_duration(FS, FC, FM)
    assert d == pytest.approx(6 / FC + 2 * 20 / FM, abs=2 / FS)  # + two 20/B guards, B = f_m
    assert min_duration(FS, FC, FM, guard=0.1) == pytest.approx(6 / FC + 0.2, abs=2 / FS)
    oracle_label(components(seed=0, duration=d + 0.01), FS, FC, FM)
    with pytest.raises(ParameterError) as e:
        oracle_label(components(seed=0, duration=d - 0.05), FS, FC, FM)
    assert e.value.name == "duration"


def test_bad_input_raises_before_work():
    c = components(seed=0)
    with pytest.raises(ParameterError) as e:
        oracle_label({k: v for k, v in c.items() if k != "mill"}, FS, FC, FM)
    assert e.value.name == "components"
    bad = dict(c, signal=c["signal"] + 1.0)
    with pytest.raises(ParameterError) as e:
        oracle_label(bad, FS, FC, FM)
    assert e.value.name == "signal"
    with pytest.raises(ParameterError) as e:
        oracle_label(components(seed=0, duration=0.3), FS, FC, FM)
    assert e.value.name == "duration"
    with pytest.raises(ParameterError):
        OracleThresholds(split_false_alarm=0.0)
    with pytest.raises(ParameterError):
        OracleThresholds().scaled("bogus", 1.5)


def test_label_vocabulary():
    assert lab.make_label({"P_i", "IDC"}) == "IDC + P_i"
    assert lab.parse_label("M_n + IDC") == {"M_n", "IDC"}
    assert lab.has("IDC + P_i", "P_i") and not lab.has("IDC + P_i", "M_n")
    with pytest.raises(ParameterError):
        lab.parse_label("M_n + X")
