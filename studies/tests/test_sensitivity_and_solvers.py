"""The sensitivity sweep changes one assumption per row; the solver study measures a plugin."""

from dataclasses import asdict

import pytest

from afford import build_graph, compile_supervisor, load_scene
from studies.ik_solvers import measure
from studies.sensitivity import table, variants


def _leaves(d, prefix=""):
    for k, v in d.items():
        if isinstance(v, dict):
            yield from _leaves(v, f"{prefix}{k}.")
        else:
            yield f"{prefix}{k}", v


def test_each_variant_changes_the_assumptions_it_names_and_nothing_else():
    rows = variants()
    base = dict(_leaves(asdict(rows.pop("as in params.py"))))
    changed = {name: {k for k, v in _leaves(asdict(p)) if v != base[k]} for name, p in rows.items()}
    assert changed == {"look window 0.3 s": {"loop.window"}, "criterion 1.0 × tolerance": {"loop.criterion"},
                       "tolerances 20 mm": {"task.lateral_tol", "task.height_tol"},
                       "no outliers, no dropouts": {"operator.outlier_rate", "operator.dropout_rate"}}


def test_the_table_has_a_row_per_variant():
    scene = load_scene("scenes/kitchen.yaml")
    rows = table(compile_supervisor(build_graph(scene), scene), trials=2, seed=0)
    assert len(rows) == 2 + len(variants())
    assert [r.split(" | ")[0].lstrip("| ") for r in rows[2:]] == list(variants())


@pytest.mark.parametrize("plugin", ["daqp", "qpoases"])
def test_an_exact_plugin_agrees_with_the_reference(plugin):
    r = measure(plugin, 6)
    assert r["ticks"] == 6 and r["rejected_ticks"] == 0 and r["max_dq_error_vs_bvls"] < 1e-6
