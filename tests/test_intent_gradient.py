"""The default model's hand-written gradient against central finite differences."""

import numpy as np
import pytest

from afford.intent.models.default import DefaultModel


@pytest.mark.parametrize("feature_set", ["scale_free", "v1", "scale_free_fit"])
@pytest.mark.parametrize("seed", [0, 1])
def test_loss_gradient_matches_finite_differences(seed, feature_set):
    rng = np.random.default_rng(seed)
    m = DefaultModel(hidden=5, l2=1e-2, feature_set=feature_set, gate=0.1)
    f, h = m.n_features, m.hidden
    # two groups of rows with different object counts, unequal sample weights
    data = []
    for n_obj, rows in ((3, 7), (5, 4)):
        Z = rng.normal(size=(rows, n_obj, f))
        y = rng.integers(n_obj, size=rows)
        w = rng.uniform(0.5, 2.0, rows)
        # the learned part's weight (DefaultModel.weight) differs from row to row
        data.append((Z, y, w, rng.normal(size=(rows, n_obj)), rng.uniform(0.0, 1.0, rows)))
    n_rows = float(sum(w.sum() for _, _, w, _, _ in data))
    th = rng.normal(0.0, 0.5, f + f * h + h + h)
    loss, grad = m._loss(th, data, n_rows)
    eps = 1e-6
    num = np.empty_like(th)
    for i in range(len(th)):
        e = np.zeros_like(th)
        e[i] = eps
        num[i] = (m._loss(th + e, data, n_rows)[0] - m._loss(th - e, data, n_rows)[0]) / (2 * eps)
    assert np.isfinite(loss)
    np.testing.assert_allclose(grad, num, rtol=1e-5, atol=1e-7)
