"""The simulated operator styles (studies.operator_styles): they differ as they claim, the
product's onset rule sees their cut trials as cut, and the augmentation keeps the path."""

import numpy as np
import pytest

from afford.intent.onset import trial_onset
from afford.intent.operator import min_jerk
from afford.intent.velocity import smoothed_speed
from studies.operator_styles import STYLES, Style, _slow_down, simulate_style
from studies.style_study import cli


def test_cut_style_trials_are_reported_as_cut():
    trials = simulate_style("cut", 6, 5, seed=3)
    ons = [trial_onset(tr.t, tr.x) for tr in trials]
    cut = [tr.meta["cut"] for tr in trials]
    under_way = [o.status in ("estimated", "unknown") for o in ons]
    # most cut trials are seen as under way, and no trial recorded from rest is
    assert sum(u and c for u, c in zip(under_way, cut)) >= 0.7 * sum(cut)
    assert not any(u and not c for u, c in zip(under_way, cut))
    err = [o.time - tr.meta["onset"] for o, tr in zip(ons, trials) if o.status == "estimated"]
    assert err and np.median(np.abs(err)) < 0.15


def test_styles_differ_in_what_they_claim():
    def peak_phase(style, seed):
        tr = simulate_style(Style(style.params, style.speed_skew), 4, 3, seed=seed)
        out = []
        for t in tr:
            on = trial_onset(t.t, t.x)
            sp = smoothed_speed(t.t, t.x)
            if on.end is not None:
                out.append((t.t[int(np.argmax(sp))] - on.time) / (on.end - on.time))
        return np.median(out)

    assert peak_phase(STYLES["quick"], 1) < peak_phase(STYLES["hesitant"], 1)
    rates = {k: round(1 / np.median(np.diff(simulate_style(k, 1, 1, seed=0)[0].t))) for k in STYLES}
    assert min(rates.values()) == 15 and max(rates.values()) == 60


def test_augmented_slow_down_keeps_the_path_and_slows_the_hand():
    # a straight 0.3 m minimum-jerk reach along x at 30 Hz, 0.3 s of rest first
    t = np.arange(0.0, 1.8, 1 / 30)
    x = np.zeros((len(t), 3))
    x[:, 0] = 0.3 * min_jerk(t - 0.3)
    t2, x2 = _slow_down(np.random.default_rng(5), t, x)
    assert np.all(np.diff(t2) > 0) and t2[-1] > t[-1] + 0.05  # longer by the hesitation
    assert np.median(np.diff(t2)) == pytest.approx(np.median(np.diff(t)))  # the same rate
    # the same path: every new sample lies on the old polyline (a straight line here)
    assert np.allclose(x2[:, 1:], 0.0) and np.all(np.diff(x2[:, 0]) >= -1e-12)
    assert x2[-1, 0] == pytest.approx(x[-1, 0], abs=1e-3)


def test_style_study_refuses_an_unknown_style(capsys):
    with pytest.raises(SystemExit) as e:
        cli(["out", "--styles", "smooth,nope"])
    assert e.value.code == 2 and "unknown style nope" in capsys.readouterr().err
