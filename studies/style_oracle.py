"""The style oracle: how well could any model do early in the reach, on a simulated style?

Issue 13 asks the shipped model to beat `mincost` by 0.05 at 10 % and 25 % of the reach on
operator styles it was not trained on. Before asking a learned model for that, this module
measures what the data allow: a Bayes classifier that **knows the held-out style's own
generator** (operator_styles.STYLES: its ranges of duration, bow, skew, speed profile,
pauses, corrections, end points, noise and its correlation, outliers) and is also given
what no model sees: the hand's true start, the true onset and the tracker's latency (in
`meta.onset`) and the trial's noise σ. For each object g it draws K reaches of the style
from the true start towards g and weighs each by the likelihood of the samples seen so far
(AR(1) noise with the style's correlation, a 3-10 cm outlier mixture at the style's rate):

    P(g | samples up to k) ∝ (1/K) Σ_j p(samples up to k | reach j towards g)

With everything it is given, its expected accuracy bounds that of any model of the
samples alone, up to Monte Carlo error (which only lowers it: `--particles` checks that)
and the few things it leaves out (1 ms timestamp jitter, 0.1 mm tremor, the pause's 2 %
rate floor). Two more oracles take the truth away (StyleOracle's docstring): `style`
knows the style only, the Bayes classifier of the samples for that person (what a model
that had learnt this very person perfectly could do), and `others` knows only the other
styles, the Bayes classifier of a leave-one-style-out fold (what a model trained
perfectly on the other people converges to; not a bound). All are scored only at
fractions of the reach up to a half, where their predictions are computed; the rows
after the last horizon repeat its answer.

`python -m studies.style_oracle DIR [--styles a,b] [--layouts N] [--particles K]
[--knows truth,style,others]` evaluates them beside `mincost` and the shipped model on
both test sets of style_study (hard and desk; the same seeds, so the first trials of its
tables) and writes style_oracle.json and style_oracle.md.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from afford.intent.dataset import Trial
from afford.intent.evaluate import horizons, score_trials, summarise
from afford.intent.models import load_model
from afford.intent.onset import trial_onset
from afford.intent.operator import min_jerk, reach_path
from afford.intent.paired import compare
from afford.intent.velocity import HandFilter
from studies.operator_styles import STYLES, Style
from studies.style_study import TEST_SETS, held_out_sets, shown_diff

FRACTIONS = (0.1, 0.25, 0.5)
OUTLIER_AXIS = 0.065 / np.sqrt(3.0)  # [m] per axis, the middle of the 3-10 cm jumps
KNOWS = ("truth", "style", "others")
CUT_GRID = 0.005  # [s] resolution of a cut draw's start time
CHUNK = 4000  # draws evaluated at once on the cut grid (memory)


class StyleOracle:
    """The Bayes classifier of the module docstring for one style (predict_trial interface).

    knows="truth": the style, and the trial's true start, onset (with the latency) and σ;
    knows="style": the style only. The start is then unknown (a flat prior, integrated out
    in closed form: the samples are the path plus one unknown offset), the onset is drawn
    from the style's own prior about the recording (rest and latency after the first
    sample; for a cut draw, the time its speed takes to reach the cut fraction of its peak
    before it), σ from the style's range, and the samples the hand filter rejects as
    outliers are left out.
    knows="others": as "style", but with every *other* style's generator as its prior
    (an equal mixture, `particles` split between them): the Bayes classifier of a
    leave-one-style-out fold, what a model trained perfectly on the other styles converges
    to (not a bound: a rule that ignores people can do better on the held-out one).
    """

    def __init__(self, style: Style | str, particles: int = 4000, seed: int = 0,
                 fractions: tuple[float, ...] = FRACTIONS, knows: str = "truth"):
        if knows not in KNOWS:
            raise ValueError(f"knows must be one of {', '.join(KNOWS)}, not {knows!r}")
        self.style = STYLES[style] if isinstance(style, str) else style
        self.particles = particles
        self.fractions = fractions
        self.knows = knows
        self.kind = {"truth": "oracle", "style": "oracle_style", "others": "oracle_others"}[knows]
        self._rng = np.random.default_rng(seed)
        others = [k for k, v in STYLES.items() if v != self.style]
        self._priors = [StyleOracle(k, max(1, particles // len(others)), seed + 1 + j, fractions, "style")
                        for j, k in enumerate(others)] if knows == "others" else [self]

    def predict_trial(self, trial: Trial) -> np.ndarray:
        """P(object) at every sample up to the trial's last horizon (the rows after repeat it)."""
        if self.knows == "truth" and ("start" not in trial.meta or "onset" not in trial.meta):
            raise ValueError("the oracle needs trials simulated with truth=True (meta start, onset)")
        on = trial_onset(trial.t, trial.x)
        h = horizons(trial, on, self.fractions)
        last = max(h.time + h.path) + 1
        t, x = trial.t[:last], trial.x[:last]
        if self.knows == "truth":
            start = np.asarray(trial.meta["start"], float)
            sigma = float(trial.meta.get("sigma", np.mean(self.style.params.sigma)))
            logp = np.stack([self._evidence_truth(start, np.asarray(o, float), t, x, sigma,
                                                  float(trial.meta["onset"]))
                             for o in trial.objects], axis=1)
        else:
            kept = _not_outliers(t, x)
            anchor = x[kept][:3].mean(axis=0)  # where the bow's frame is taken from
            ev = np.stack([np.stack([p._evidence_style(anchor, np.asarray(o, float), t, x, kept)
                                     for o in trial.objects], axis=1) for p in self._priors])
            logp = _log_mean_exp(ev)  # the priors' equal mixture
        logp -= logp.max(axis=1, keepdims=True)
        P = np.exp(logp)
        P /= P.sum(axis=1, keepdims=True)
        out = np.empty((len(trial.t), len(trial.objects)))
        out[:last] = P
        out[last:] = P[-1]
        return out

    def _evidence_truth(self, start, obj, t, x, sigma, onset) -> np.ndarray:
        """log mean_j p(samples up to k | reach j towards obj), for every k."""
        pred = _paths(self._draw(start, obj), start, t - onset)  # (K, N, 3)
        r = x[None] - pred
        op = self.style.params
        gap = np.maximum(1, np.rint(np.diff(t) * op.rate)).astype(float)
        rho = op.noise_corr ** gap  # AR(1) across dropped frames
        v = r.copy()
        v[:, 1:] -= rho[None, :, None] * r[:, :-1]
        var = np.concatenate([[sigma ** 2], sigma ** 2 * (1.0 - rho ** 2)])
        sq = np.sum(v * v, axis=2)  # (K, N)
        ll = -0.5 * sq / var - 1.5 * np.log(2 * np.pi * var)
        eps = op.outlier_rate
        if eps > 0.0:
            var_o = var + OUTLIER_AXIS ** 2
            ll_o = -0.5 * sq / var_o - 1.5 * np.log(2 * np.pi * var_o)
            ll = np.logaddexp(np.log1p(-eps) + ll, np.log(eps) + ll_o)
        return _log_mean_exp(np.cumsum(ll, axis=1))

    def _evidence_style(self, anchor, obj, t, x, kept) -> np.ndarray:
        """As _evidence_truth, with start, onset and σ unknown (the class docstring)."""
        st, op, rng, K = self.style, self.style.params, self._rng, self.particles
        draw = self._draw(anchor, obj)
        onset = t[0] + rng.uniform(*op.rest, K) + rng.uniform(*op.latency, K)
        cut = rng.uniform(size=K) < st.cut_rate
        if cut.any():
            reach = _cut_time(draw, anchor, rng.uniform(*st.cut_speed, K))
            onset = np.where(cut, t[0] - reach - rng.uniform(0.0, 1.0 / op.rate, K), onset)
        sigma = rng.uniform(*op.sigma, K)[:, None]
        moved = _paths(draw, anchor, t[None, :] - onset[:, None]) - anchor
        r = (x[None] - moved) * kept[None, :, None]  # = start + noise under this draw
        n = np.cumsum(kept)
        s1 = np.cumsum(r, axis=1)
        spread = np.cumsum(np.sum(r * r, axis=2), axis=1) - np.sum(s1 * s1, axis=2) / n
        ll = -0.5 * spread / sigma ** 2 - 1.5 * (n - 1) * np.log(2 * np.pi * sigma ** 2)
        return _log_mean_exp(ll)

    def _draw(self, start, obj) -> dict:
        """K reaches' parameters, as operator.plan_reach and operator_styles.styled_reach
        draw them, towards obj from start."""
        st, op, rng, K = self.style, self.style.params, self._rng, self.particles

        def u(r, size=K):
            return rng.uniform(r[0], r[1], size)

        goal = obj + np.stack([np.zeros(K), np.zeros(K), u(op.approach_height)], axis=1)
        goal = goal + rng.normal(0.0, op.endpoint, (K, 3))
        T = u(op.duration)
        delta = goal - start
        dist = np.linalg.norm(delta, axis=1, keepdims=True)
        axis = delta / np.maximum(dist, 1e-9)
        e1 = np.cross(axis, [0.0, 0.0, 1.0])
        flat = np.linalg.norm(e1, axis=1) < 1e-6
        e1[flat] = np.cross(axis[flat], [1.0, 0.0, 0.0])
        e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
        e2 = np.cross(axis, e1)
        phi = rng.uniform(0.0, 2 * np.pi, K)[:, None]
        bow = u(op.bow)[:, None] * dist * (np.cos(phi) * e1 + np.sin(phi) * e2)
        corrected = rng.uniform(size=K) < op.submovement
        aim = goal - u(op.undershoot)[:, None] * delta + rng.normal(0.0, op.aim_error, (K, 3))
        aim = np.where(corrected[:, None], aim, goal)
        paused = rng.uniform(size=K) < st.pause_rate
        return {"goal": goal, "T": T, "bow": bow, "skew": u(op.bow_skew), "aim": aim,
                "corrected": corrected, "sub_T": u((0.25, 0.4)), "sub_start": T * u((0.7, 0.9)),
                "power": u(st.speed_skew), "pause_at": u(st.pause_at) * T, "pause": u(st.pause),
                "depth": np.where(paused, u(st.pause_depth), 0.0)}


def _paths(d: dict, start, elapsed) -> np.ndarray:
    """The drawn reaches (d: StyleOracle._draw's, or rows of it) at the elapsed times,
    (K, N, 3): operator.Reach.position and operator_styles.StyledReach, vectorised."""
    K = len(d["T"])
    col = {k: (v[:, None] if v.ndim == 1 else v) for k, v in d.items()}
    e = np.broadcast_to(elapsed, (K, np.shape(elapsed)[-1]))  # (N,) or one row per draw
    nominal = np.maximum(e, 0.0)
    if d["depth"].any():  # the time rate dips by depth·cos² over the pause (closed form)
        c, ln = col["pause_at"], col["pause"]
        z1 = np.clip((nominal - c) / ln, -0.5, 0.5)
        z0 = np.clip(-c / ln, -0.5, 0.5)
        prim = lambda z: z / 2 + np.sin(2 * np.pi * z) / (4 * np.pi)  # noqa: E731
        nominal = nominal - col["depth"] * ln * (prim(z1) - prim(z0))
    Tc = col["T"]
    tau = np.clip(nominal / Tc, 0.0, 1.0)
    warped = np.where(nominal < Tc, Tc * tau ** col["power"], nominal)
    s2 = np.where(col["corrected"], min_jerk((warped - col["sub_start"]) / col["sub_T"]), 0.0)
    row = lambda v: v[:, None]  # noqa: E731  # one vector per draw, against its N samples
    return reach_path(min_jerk(warped / Tc), col["skew"], start, row(d["aim"]), row(d["bow"]),
                      (s2, row(d["goal"])))


def _cut_time(d: dict, start, fraction: np.ndarray) -> np.ndarray:
    """Per draw, the time from its onset until its speed first reaches `fraction` of its
    peak (operator_styles._cut), on a CUT_GRID grid over its motion."""
    K = len(d["T"])
    span = float(np.max(d["T"] + d["pause"] * (d["depth"] > 0))) * 1.05 + 0.1
    g = np.arange(0.0, span, CUT_GRID)
    out = np.empty(K)
    for a in range(0, K, CHUNK):
        rows = {k: v[a:a + CHUNK] for k, v in d.items()}
        v = np.linalg.norm(np.diff(_paths(rows, start, g), axis=1), axis=2) / CUT_GRID
        out[a:a + CHUNK] = g[np.argmax(v >= fraction[a:a + CHUNK, None] * v.max(axis=1, keepdims=True), axis=1)]
    return out


def _not_outliers(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    """The samples the hand filter (velocity.HandFilter, as every model runs it) accepts."""
    f = HandFilter()
    kept = np.ones(len(t), bool)
    for k in range(len(t)):
        f.update(float(t[k]), x[k])
        kept[k] = f.rejects == 0
    return kept


def _log_mean_exp(ll: np.ndarray) -> np.ndarray:
    top = ll.max(axis=0)
    return top + np.log(np.mean(np.exp(ll - top), axis=0))


def _log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def main(out: Path, styles: tuple[str, ...] = (), layouts: int = 60, particles: int = 4000,
         knows: tuple[str, ...] = ("truth",)) -> dict:
    out.mkdir(parents=True, exist_ok=True)
    res: dict = {"particles": particles, "layouts_per_space": layouts, "fractions": FRACTIONS,
                 "knows": list(knows), "test_sets": {name: {} for name in TEST_SETS}}
    names = list(STYLES)
    for i, held in enumerate(names):
        if styles and held not in styles:
            continue
        for name, test in held_out_sets(held, i, layouts, truth=True).items():
            onsets = [trial_onset(tr.t, tr.x) for tr in test]
            models: dict = {o.kind: o for o in (StyleOracle(held, particles, seed=i, knows=k) for k in knows)}
            models.update({"mincost": load_model("mincost"), "shipped": load_model("default")})
            scores, accuracy = {}, {}
            for k, m in models.items():
                scores[k] = score_trials(m, test, FRACTIONS, onsets=onsets)
                accuracy[k] = summarise(scores[k])["accuracy_at_fraction"]
                _log(f"{held} ({name}): {k} {accuracy[k]}")
            res["test_sets"][name][held] = {
                "trials": len(test),
                "accuracy_at_fraction": accuracy,
                "against_mincost": {k: _fractions(compare(scores[k], scores["mincost"]))
                                    for k in models if k != "mincost"},
            }
    (out / "style_oracle.json").write_text(json.dumps(res, indent=1) + "\n")
    (out / "style_oracle.md").write_text(markdown(res))
    return res


def _fractions(paired: dict) -> dict:
    return {kind: paired[kind] for kind in ("time", "path")}


def markdown(res: dict) -> str:
    """Per test set, one row per style and model: accuracy at 10/25/50 % of the reach, then
    each model − mincost with its exact McNemar p."""
    return "\n".join(f"### Test set: {name}\n\n" + _tables(res, by_style)
                     for name, by_style in res["test_sets"].items() if by_style)


def _tables(res: dict, by_style: dict) -> str:
    rows = ["| style (trials) | model | 10 % time | 25 % | 50 % | 10 % path | 25 % | 50 % |",
            "|---|---|---|---|---|---|---|---|"]
    pair = ["| style | model | horizon | − mincost [95 % CI] | p |", "|---|---|---|---|---|"]
    for held, r in by_style.items():
        for j, (k, a) in enumerate(r["accuracy_at_fraction"].items()):
            cells = [f"{a[kind][str(f)]:.2f}" for kind in ("time", "path") for f in res["fractions"]]
            rows.append(f"| {held + ' (' + str(r['trials']) + ')' if j == 0 else ''} | {k} | "
                        + " | ".join(cells) + " |")
        for k, paired in r["against_mincost"].items():
            for kind in ("time", "path"):
                for f in res["fractions"]:
                    c = paired[kind][str(f)]
                    pair.append(f"| {held} | {k} | {100 * f:.0f} % {kind} | {shown_diff(c)} | {c['p']:.2g} |")
    return "\n".join(rows) + "\n\n" + "\n".join(pair) + "\n"


def cli(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="python -m studies.style_oracle",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("out", nargs="?", default="style-oracle", help="folder for style_oracle.json and .md")
    ap.add_argument("--styles", default="", help=f"styles, comma-separated (default: all of {', '.join(STYLES)})")
    ap.add_argument("--layouts", type=int, default=60, help="layouts per space and style (style_study's is 60)")
    ap.add_argument("--particles", type=int, default=4000, help="reaches drawn per object (K)")
    ap.add_argument("--knows", default="truth",
                    help="oracles, comma-separated: truth (the style and the trial's start, onset "
                         "and noise), style (the style only), others (the other styles only)")
    a = ap.parse_args(argv)
    styles = tuple(x for x in a.styles.split(",") if x)
    knows = tuple(x for x in a.knows.split(",") if x)
    unknown = [x for x in styles if x not in STYLES]
    if unknown:
        ap.error(f"unknown style {', '.join(unknown)} (expected {', '.join(STYLES)})")
    if not knows or any(k not in KNOWS for k in knows):
        ap.error(f"--knows takes {', '.join(KNOWS)}, comma-separated, not {a.knows!r}")
    if a.layouts < 1 or a.particles < 1:
        ap.error("--layouts and --particles must be at least 1")
    main(Path(a.out), styles, a.layouts, a.particles, knows)


if __name__ == "__main__":
    cli()
