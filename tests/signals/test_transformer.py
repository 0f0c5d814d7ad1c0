"""IndicatorTransformer: scikit-learn conventions, NA4* baseline, Pipeline use."""

import numpy as np
import pandas as pd
import pytest
from sklearn.base import clone
from sklearn.linear_model import LogisticRegression
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler

from gearvib.errors import ParameterError
from gearvib.signals import INDICATOR_NAMES, IndicatorTransformer

from .synth import gear_signal

FS = 20000.0


def test_params_clone_and_feature_names():
    tr = IndicatorTransformer(fs=FS, rotation_frequency=500 / 60, teeth=66,
                              indicators=["rms", "fm4"])
    c = clone(tr)
    assert c.get_params() == tr.get_params()
    assert list(tr.get_feature_names_out()) == ["rms", "fm4"]
    with pytest.raises(ParameterError) as e:
        IndicatorTransformer(indicators=["bogus"]).fit([np.zeros(10)])
    assert e.value.name == "indicators"


def test_fit_learns_the_healthy_residual_variance():
    # white noise of sd σ: the TSA averages R revolutions, residual variance ≈ σ²/R
    sigma, rpm, dur = 2.0, 600.0, 5.0  # R = 50 revolutions of 2000 samples
    rng = np.random.default_rng(32)
    X = [sigma * rng.standard_normal(int(dur * FS)) for _ in range(4)]
    tr = IndicatorTransformer(fs=FS, rotation_frequency=rpm / 60, teeth=40).fit(X)
    assert tr.baseline_variance_ == pytest.approx(sigma**2 / 50, rel=0.05)
    # with labels only y == 0 rows count
    y = np.array([0, 0, 1, 1])
    X2 = X[:2] + [10 * X[2], 10 * X[3]]
    tr2 = IndicatorTransformer(fs=FS, rotation_frequency=rpm / 60, teeth=40).fit(X2, y)
    assert tr2.baseline_variance_ == pytest.approx(sigma**2 / 50, rel=0.05)


def test_transform_table_and_per_row_rpm():
    xs = [gear_signal(duration=1.5, rpm=r, seed=s) for r, s in ((500.0, 1), (600.0, 2))]
    X = pd.DataFrame({"signal": xs, "rotation_frequency": [500 / 60, 600 / 60]},
                     index=["a", "b"])
    out = IndicatorTransformer(fs=FS, teeth=66).set_output(transform="pandas").fit(X).transform(X)
    assert list(out.columns) == list(INDICATOR_NAMES)
    assert list(out.index) == ["a", "b"]
    # the AM at each row's own shaft rate is found: sidebands 0.1 × 0.5 each side
    np.testing.assert_allclose(out["sideband_index"], 0.05, rtol=0.1)
    assert np.all(np.isfinite(out["na4_star"]))


def test_pipeline_separates_cracked_from_healthy():
    sev = [0.0] * 6 + [1.5] * 6
    X = [gear_signal(duration=1.0, crack=c, seed=i) for i, c in enumerate(sev)]
    y = (np.array(sev) > 0).astype(int)
    pipe = make_pipeline(
        IndicatorTransformer(fs=FS, rotation_frequency=500 / 60, teeth=66,
                             indicators=["fm4", "kurtosis", "na4"]),
        StandardScaler(), LogisticRegression())
    pipe.fit(X, y)
    assert pipe.score(X, y) == 1.0
    X_new = [gear_signal(duration=1.0, crack=c, seed=100 + i) for i, c in enumerate((0, 1.5))]
    np.testing.assert_array_equal(pipe.predict(X_new), [0, 1])


def test_default_output_is_an_array_and_set_output_gives_a_dataframe():
    X = np.stack([gear_signal(duration=1.0, seed=s) for s in range(2)])
    names = ["rms", "kurtosis", "fm4"]
    tr = IndicatorTransformer(fs=FS, teeth=66, indicators=names).fit(X)
    a = tr.transform(X)
    assert type(a) is np.ndarray and a.shape == (2, 3)
    # the columns are the indicators, in the order asked (independent check of rms, kurtosis)
    np.testing.assert_allclose(a[:, 0], np.sqrt(np.mean(X**2, axis=1)), rtol=1e-12)
    Xc = X - X.mean(axis=1, keepdims=True)
    np.testing.assert_allclose(a[:, 1], np.mean(Xc**4, axis=1) / np.mean(Xc**2, axis=1) ** 2,
                               rtol=1e-12)
    df = tr.set_output(transform="pandas").transform(X)
    assert isinstance(df, pd.DataFrame) and list(df.columns) == names
    np.testing.assert_array_equal(df.to_numpy(), a)
    # a DataFrame X keeps its index; the config survives clone (Pipeline CV clones)
    Xd = pd.DataFrame({"signal": list(X)}, index=["p", "q"])
    out = clone(tr).fit(Xd).transform(Xd)
    assert list(out.index) == ["p", "q"] and list(out.columns) == names
    assert list(tr.set_output(transform="default").get_feature_names_out()) == names


def test_an_rpm_column_is_refused_not_read_as_hz():
    X = pd.DataFrame({"signal": [gear_signal(duration=1.0)], "rpm": [500.0]})
    with pytest.raises(ParameterError) as e:
        IndicatorTransformer(fs=FS, teeth=66).fit(X)
    assert e.value.name == "X" and "rotation_frequency" in str(e.value)
    with pytest.raises(TypeError):
        IndicatorTransformer(fs=FS, rpm=500.0)  # the old keyword is gone, not reinterpreted
