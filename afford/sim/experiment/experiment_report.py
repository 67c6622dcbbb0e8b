"""`report.md`: each result beside the paper's, with its statistics, worded from the numbers.

Nothing here is fixed in advance: the verdict on "6 s → 3 s" and the explanations are
chosen from the summary's values (whatever they turn out to be).
"""

from __future__ import annotations

from pathlib import Path


def _s(v: float) -> str:
    return f"{v:.2f} s"


def _ci(v) -> str:
    return f"[{v[0]:.2f}, {v[1]:.2f}]"


def _pci(v) -> str:
    return f"[{100 * v[0]:.0f}, {100 * v[1]:.0f}] %"


def _p(p: float) -> str:
    return "< 0.0001" if p < 1e-4 else f"{p:.4f}"


def _pct(v: float) -> str:
    return f"{100 * v:.1f} %"


def verdict(tt: dict) -> str:
    """One sentence on "halves the time", from the ratio of means and its interval."""
    r, lo, hi = tt["ratio_of_means"], tt["ratio_interval"][0], tt["ratio_interval"][1]
    cut = 1.0 - 1.0 / r if r > 0 else 0.0
    if lo >= 2.0:
        return (f"The fixture halves the task time or better: the time without it is {r:.2f} × the "
                f"time with it (95 % bootstrap interval {lo:.2f}-{hi:.2f}), the paper's 6 s → 3 s being 2 ×.")
    if hi >= 2.0 and lo > 1.0:
        return (f"The fixture shortens the task by a factor {r:.2f} (95 % interval {lo:.2f}-{hi:.2f}): "
                f"consistent with the paper's halving (2 ×), though the interval also allows less.")
    if lo > 1.0:
        return (f"The fixture does not halve the time in simulation: it shortens it by {100 * cut:.0f} % "
                f"(ratio {r:.2f}, 95 % interval {lo:.2f}-{hi:.2f}; the paper's 6 s → 3 s is 2 ×).")
    return (f"The fixture does not make the task reliably shorter in simulation (ratio {r:.2f}, "
            f"95 % interval {lo:.2f}-{hi:.2f}; the paper's 6 s → 3 s is 2 ×).")


def _why(s: dict) -> list[str]:
    c, near = s["conditions"], s["time_near_s"]
    f, n = c["fixture"], c["no_fixture"]
    out = ["Why, in this model (from the numbers of this run):", ""]
    for k, label in (("no_fixture", "without"), ("fixture", "with")):
        tt, tn = s["task_time_s"][k]["mean"], near[k]["mean"]
        out.append(f"- {label} the fixture the gripper first comes within 3 cm of the grasp point at "
                   f"{_s(tn)} on average and the grasp follows {_s(tt - tn)} later; the operator makes "
                   f"{c[k]['corrections_mean']:.1f} corrective sub-movements per trial.")
    dn = near["no_fixture"]["mean"] - near["fixture"]["mean"]
    dt = s["task_time_s"]["no_fixture"]["mean"] - s["task_time_s"]["fixture"]["mean"]
    share = dn / dt if abs(dt) > 1e-9 else 0.0
    out.append(f"- Getting near takes {dn:+.2f} s longer without the fixture, {100 * share:.0f} % of the "
               f"{dt:+.2f} s difference: the rest is the final alignment. Inside ACTION(lid) the funnel scales the lateral offset by α = log(1 + z), "
               f"so near the grasp height the gripper sits on the knob's axis whatever the hand does: "
               f"the operator has only the height to get right. Without it, the lateral error of the hand "
               f"(primary-reach scatter, undershoot, and the Kinect's tracking noise, which the IK passes "
               f"on to the gripper) must itself fall within {1000 * s['params']['task']['lateral_tol']:.0f} mm "
               f"and stay there for the dwell.")
    out.append(f"- Final lateral error at the close: {1000 * f['final_error_m']['mean']:.1f} mm with the "
               f"fixture, {1000 * n['final_error_m']['mean']:.1f} mm without (mean).")
    rows = s.get("noise_sweep")
    if rows:
        parts = [f"σ = {1000 * r['sigma_m']:.1f} mm: {r['no_fixture']['mean_time_s']:.2f} s → "
                 f"{r['fixture']['mean_time_s']:.2f} s" for r in rows]
        out.append("- The benefit depends mostly on the tracking noise (mean time without → with, "
                   "noise fixed per axis): " + "; ".join(parts) + ". The paper does not report its "
                   "tracking noise; the simulated operator's range (3-10 mm) is used in the main run.")
    return out


def _chain(s: dict) -> list[str]:
    """The fixture switched on by each classifier instead of the geometric intention."""
    c, tests = s["conditions"], s["tests"]
    keys = [k for k in c if k.startswith("classifier_")]
    if not keys:
        return []
    out = ["## The paper's chain: a classifier switches the fixture on", "",
           "The same trials with the fixture on and the intention from a classifier trained on the 45 "
           "reaches of the intention part (through afford.intent's trigger: p ≥ 0.8 held 0.15 s), "
           "instead of the run time's geometric intention.", "",
           "| intention | ACTION(lid) entered, mean | mean time | median | success | wrong goal first (trials) | time in a wrong ACTION | vs geometric |",
           "|---|---|---|---|---|---|---|---|"]
    for k in ["fixture"] + keys:
        v = c[k]
        t = tests.get(f"{k}_vs_geometric", {})
        vs = (f"{t['mean_difference']:+.2f} s {_ci(t['t_interval'])}" if "t_interval" in t else "")
        label = "geometric" if k == "fixture" else k.removeprefix("classifier_")
        out.append(f"| {label} | {_s(v['engaged_s']['mean'])} | {_s(v['task_time_s']['mean'])} | {_s(v['task_time_s']['median'])} | "
                   f"{_pct(v['success_rate'])} | {v['wrong_first']} | {v['time_in_wrong_action_s']:.2f} s | {vs} |")
    out += ["", "A classifier can engage earlier than the geometric rule (before the hand is in the funnel) "
            "and can be wrong; a wrong or early engagement is left by the leave rule, and the trigger then "
            "blocks the same target for up to 1 s (its refractory time)."]
    base = c["fixture"]["task_time_s"]["values"]
    for k in keys:
        other = c[k]["task_time_s"]["values"]
        same = sum(abs(a - b) < 1e-9 for a, b in zip(base, other))
        out.append(f"- {k.removeprefix('classifier_')}: {same} of {len(base)} trials take exactly as long as "
                   "with the geometric intention (engaging earlier gains nothing by itself: the fixture acts "
                   "only inside the funnel, and the time is set by the final alignment); the others differ "
                   "by an exit, a re-engagement or a wrong first goal.")
    return out


def _intent(s: dict) -> list[str]:
    it = s["intent"]
    out = ["## Intention (paper Fig. 4)", "",
           f"{it['trajectories']} simulated reaches (3 objects × 3 positions × 5), {it['segments']} whole 1 s "
           f"segments (the paper: 93), {it['folds']}-fold cross-validation by repetition.", "",
           "| model | segments right | accuracy | 95 % Wilson |", "|---|---|---|---|"]
    for k, r in it["models"].items():
        out.append(f"| {k} | {r['correct']} / {r['segments']} | {_pct(r['accuracy'])} | {_pci(r['accuracy_ci'])} |")
    out.append("")
    for k, r in it["models"].items():
        labels, m = r["confusion"]["labels"], r["confusion"]["matrix"]
        out += [f"Confusion, {k} (rows true, columns predicted):", "",
                "| | " + " | ".join(labels) + " |", "|---" * (len(labels) + 1) + "|"]
        out += [f"| **{a}** | " + " | ".join(str(v) for v in row) + " |" for a, row in zip(labels, m)]
        out.append("")
    paper = it["models"]["paper"]["accuracy"]
    word = "a low failure rate, as the paper's" if paper >= 0.9 else "more failures than the paper's \"very low failure rate\""
    out.append(f"The paper's network, on simulated reaches, gives {word} ({_pct(1 - paper)} of segments wrong).")
    return out


def _wrong(s: dict) -> list[str]:
    c, tests = s["conditions"], s["tests"]
    out = ["## When the assistance is wrong", "",
           "| condition | mean time | median | success | funnel exits (trials) | grasp applied |",
           "|---|---|---|---|---|---|"]
    for k, v in c.items():
        if k.startswith("classifier_"):
            continue
        out.append(f"| {k} | {_s(v['task_time_s']['mean'])} | {_s(v['task_time_s']['median'])} | "
                   f"{_pct(v['success_rate'])} | {v['funnel_exits']} ({v['trials_with_exit']}) | "
                   f"{v['grasp_applied']} / {s['trials']} |")
    out.append("")
    for key, text in (("wrong_goal_cost", "Wrong goal first (ACTION(scoop) before ACTION(lid)) costs"),
                      ("leave_cost_with_fixture", "Leaving the funnel and coming back costs, with the fixture,"),
                      ("leave_fixture_benefit", "After leaving and coming back, the fixture still saves")):
        if key in tests and "t_interval" in tests[key]:
            t = tests[key]
            out.append(f"- {text} {t['mean_difference']:+.2f} s on average (95 % t interval {_ci(t['t_interval'])}"
                       + (f", Wilcoxon p {_p(t['wilcoxon']['p'])}" if "wilcoxon" in t else "") + ").")
    if "wrong_goal" in c:
        w, g = c["wrong_goal"]["time_in_wrong_action_s"], s.get("geometry", {})
        out.append(f"- Why a wrong first goal costs {'little' if abs(tests.get('wrong_goal_cost', {}).get('mean_difference', 0)) < 0.25 else 'this much'}: "
                   f"the supervisor spent {w:.2f} s on average in the wrong ACTION state. The paper's funnel "
                   f"acts only inside its own radius; the wrong intention comes when the hand enters the lid's "
                   f"funnel (that is when the intention fires), and the {g.get('wrong_goal')}'s axis is "
                   f"{g.get('axis_distance_m', float('nan')):.2f} m from the lid's (radii {g.get('wrong_radius', float('nan')):.2f} "
                   f"and {g['radius']:.2f} m): {'the funnels do not overlap, so nothing pulled the gripper' if g.get('axis_distance_m', 0) > g['radius'] + g.get('wrong_radius', 0) else 'the funnels overlap, so the wrong one could pull the gripper'}; the "  # noqa: E501
                   "leave rule for a funnel never entered (5 cm farther from its point than on entry) freed the "
                   "state, and the lid's fixture came that much later. A wrong goal whose funnel holds the hand "
                   "would pull the gripper towards the wrong axis until the hand left it laterally: the "
                   "leave-the-funnel rows show what leaving and coming back costs.")
    out += ["", "Funnel exits are the supervisor's applied `leave` events; without the fixture the machine "
            "still runs (its states are entered and left), only the reference passes through unchanged. "
            "\"Grasp applied\" counts the trials whose close the supervisor took as a `grasp` (gripper within "
            "3 cm of the grasp point in ACTION(lid)); a close in FREE_MOTION (after an exit whose return the "
            "geometric intention did not see as heading in) is not one."]
    return out


def write_report(path: Path, s: dict) -> Path:
    tt, sr, fe = s["tests"]["task_time"], s["tests"]["success"], s["tests"]["final_error"]
    T = s["task_time_s"]
    lines = [
        "# The paper's experiment on the simulated operator", "",
        f"Scene `{s['scene']}`, seed {s['seed']}, {s['trials']} paired trials per condition"
        + (" (quick run)" if s["quick"] else "") + ". The operator model and its sources: docs/experiment.md.", "",
        "## Results beside the paper's", "",
        "| quantity | paper | this run |", "|---|---|---|",
        f"| task time without fixture, mean (median) | 6 s | {_s(T['no_fixture']['mean'])} ({_s(T['no_fixture']['median'])}) |",
        f"| task time with fixture, mean (median) | 3 s | {_s(T['fixture']['mean'])} ({_s(T['fixture']['median'])}) |",
        f"| ratio of means without / with | 2 | {tt.get('ratio_of_means', float('nan')):.2f} {_ci(tt.get('ratio_interval', [0, 0]))} |",
        f"| success rate without / with | not reported | {_pct(sr['a'])} {_pci(sr['a_ci'])} / {_pct(sr['b'])} {_pci(sr['b_ci'])} |",
        f"| final lateral error without / with, mean | \"improved\" (Figs. 8, 9) | "
        f"{1000 * s['final_error_m']['no_fixture']['mean']:.1f} mm / {1000 * s['final_error_m']['fixture']['mean']:.1f} mm |",
        f"| intention segments | 93 | {s['intent']['segments']} |",
        f"| intention accuracy, paper's network | \"a very low failure rate\" | {_pct(s['intent']['accuracy'])} {_pci(s['intent']['accuracy_ci'])} |",
        "", verdict(tt) if "ratio_of_means" in tt else "Too few trials for a verdict.", "",
        "## Statistics (task time, paired: without − with)", "",
        f"- mean difference {tt['mean_difference']:+.2f} s, median {tt['median_difference']:+.2f} s",
    ]
    if "t_interval" in tt:
        lines += [f"- 95 % t interval {_ci(tt['t_interval'])} s, bootstrap {_ci(tt['bootstrap_interval'])} s",
                  f"- paired t-test: t({tt['t_test']['df']}) = {tt['t_test']['t']:.2f}, p {_p(tt['t_test']['p'])}; "
                  f"Cohen's d_z = {tt['cohens_dz']:.2f}" if "t_test" in tt else "- no variance in the differences",
                  f"- Wilcoxon signed-rank: W = {tt['wilcoxon']['statistic']:.1f} over {tt['wilcoxon']['nonzero']} "
                  f"non-zero pairs, p {_p(tt['wilcoxon']['p'])}; rank-biserial r = {tt['rank_biserial']:.2f}"
                  if "wilcoxon" in tt else "- every pair equal: no signed-rank test"]
    lines += [f"- success: {sr['discordant'][0]} pairs succeeded only without, {sr['discordant'][1]} only with "
              f"the fixture; exact McNemar p {_p(sr['mcnemar_p'])}",
              f"- final lateral error, mean difference {1000 * fe['mean_difference']:+.1f} mm"
              + (f" (95 % t interval {1000 * fe['t_interval'][0]:.1f} to {1000 * fe['t_interval'][1]:.1f} mm)"
                 if "t_interval" in fe else ""),
              "- a failure counts with the time limit "
              f"({s['params']['task']['time_limit']:.0f} s) as its time, which understates its true time", ""]
    lines += _why(s) + [""] + _wrong(s) + [""] + _chain(s) + [""] + _intent(s) + [""]
    lines += ["## Figures", ""] + [f"- `{f}`" for f in s["figures"]] + [""]
    lines += ["## What this is not", "",
              "One simulated operator, whose every parameter is named with its source in docs/experiment.md; "
              "a kinematic robot (the joint command is the next joint state) without collisions, so a gripper "
              "that goes below the knob is not stopped by it; in the main conditions the run time's geometric "
              "intention (inside the funnel and heading in) switches the fixture on, and the classifier-chained "
              "conditions are measured beside them. The paper had one "
              "human subject and reports no spread, so its 6 s and 3 s are compared as means.", ""]
    path.write_text("\n".join(lines), encoding="utf-8")
    return path
