"""The shipped model's per-sample scoring, made cheaper, gives the probabilities it gave:
a golden copy of the model and its probabilities on a few trials (recorded before the
scoring was rewritten) must agree to 1e-12."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from afford.intent.dataset import trial_from_json
from afford.intent.models import load_model

DATA = Path(__file__).parent / "data"


def test_the_default_model_scores_as_it_did():
    golden = json.loads((DATA / "intent_default_fit_probs.json").read_text())
    model = load_model(str(DATA / golden["model"]))
    for k, g in enumerate(golden["trials"]):
        P = model.predict_trial(trial_from_json(g["trial"], f"golden trial {k}"))
        np.testing.assert_allclose(P, np.array(g["probs"]), rtol=0, atol=1e-12, err_msg=f"trial {k}")
