"""Train a learned labeller on one dataset's oracle labels, apply it blind to another.

The issue's protocol for the blind classifier: trained on the oracle labels
of a design *wider* than the paper's (more seeds, intermediate levels),
judged there by grouped cross-validation (groups: the mill runs, ``op_id``),
then applied to the paper design's signals, which it never saw — its
accuracy against the paper design's oracle labels is a second, independent
check.
"""

from __future__ import annotations

from typing import Any

import pandas as pd

from gearvib.classify import runner
from gearvib.classify.evaluation import grouped_cv
from gearvib.errors import ParameterError


def transfer_labels(train_ds: Any, train_oracle: pd.DataFrame, target_ds: Any,
                    target_oracle: pd.DataFrame, kind: str = "blind", *,
                    channel: str = runner.DEFAULT_CHANNEL,
                    n_splits: int = 5) -> runner.LearnedLabels:
    """``kind`` (``blind`` or ``rules``) trained on ``train_ds``, labels of ``target_ds``.

    Parameters
    ----------
    train_ds, target_ds : gearvib.dataset.Dataset
        Datasets (same sampling frequency and gear set-up).
    train_oracle, target_oracle : DataFrame
        :func:`gearvib.classify.runner.oracle_labels` of each (the target's
        only gives the cases to label; its labels are not used).
    kind : str
        A learner of :data:`gearvib.classify.runner.LEARNERS`.

    Returns
    -------
    LearnedLabels
        ``labels``: predictions for the target's cases (index ``case_id``);
        ``cv``: the grouped cross-validation on the training dataset;
        ``model``: the pipeline fitted on every training case.
    """
    if kind not in runner.LEARNERS:
        raise ParameterError("classifier", kind, "must be one of " + ", ".join(runner.LEARNERS))
    train_oracle = train_oracle[train_oracle["label"].notna()].reset_index(drop=True)
    if train_oracle.empty:
        raise ParameterError("training dataset", "no case with an oracle label",
                             "must hold labelled cases to train on")
    setup = runner.gear_setup(train_oracle)
    target_setup = runner.gear_setup(target_oracle)
    if target_setup != setup:
        raise ParameterError("training dataset", setup,
                             f"must have the target's fs and gear set-up {target_setup}")
    pipe = runner.LEARNERS[kind](setup["fs"], teeth=setup["teeth"],
                                 teeth_mate=setup["teeth_mate"])
    X_train = runner.observable(train_ds, train_oracle, channel)
    feats = pipe[0].fit(X_train).transform(X_train)
    y = train_oracle["label"].to_numpy(dtype=object)
    groups = train_oracle["op_id"].astype(str).to_numpy()
    tail = pipe[1:]
    cv = grouped_cv(tail, feats, y, groups, n_splits=n_splits, name=kind)
    from sklearn.base import clone

    fitted_tail = clone(tail).fit(feats, y)
    model = type(pipe)([pipe.steps[0], *fitted_tail.steps])
    X_target = runner.observable(target_ds, target_oracle, channel)
    pred = model.predict(X_target)
    return runner.LearnedLabels(pd.Series(pred, index=target_oracle["case_id"].to_numpy()),
                                cv, model)
