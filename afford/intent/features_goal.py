"""Per-object features of the `learned` model, computed for many scoring steps at once.

Every feature is an instantaneous function of the hand's filtered state (position p,
velocity v), its movement's start S and path length L (features.Kinematics), and the
goals G = objects + δ: the point the operator's hand stops at, offset from each object by
one learned δ [m] in the robot base frame (a gripper approaching from above stops some
centimetres above the object's point). Nothing is kept between steps, so training
computes the features of all its steps as array expressions, and the run time computes
one step's the same way, with the same code (a fixed number of numpy operations,
whatever the object count).

Shapes: p, v, S (m, 3); L (m,); G (m, n, 3). Per object i (R = the mean |S − G_i|, at
least MIN_SCALE):

  excess     L + |p − G_i| − |S − G_i| [m]: the minimum-cost predictor's cost
  cos        w cos of the angle between v and G_i − p (w = |v|² / (|v|² + V0²): the
             direction of a slow hand is the tracker's noise)
  bow_cos    w cos between v and the tangent of the single-bow path S → G_i through p
             (features._bow_cos, the same parabola; cos where p is not between 5 % and
             95 % along the line)
  bow, bow2  the hand's offset from the line S → G_i, per |S − G_i|, and its square
             (how this person curves)
  along, along2  the hand's progress along that line, (p − S)·(G_i − S) / |G_i − S|²
  bow_along  bow · along
  d          |p − G_i| / R
  rest_d     (1 − w) d: the distance of a hand that has (nearly) stopped
  prog, prog2  the fraction of the reach done if G_i is the goal, L / (L + |p − G_i|), and
             its square
  rate, rate2  the speed per the reach's length if G_i is the goal, |v| / (L + |p − G_i|)
             [1/s] (how fast this person reaches, for its length), and its square
  prog_rate  prog · rate: with the four above, a quadratic log-likelihood of where in its
             speed profile the hand is, for each goal
  peak_bow, peak_bow2  the peak bow of the single-bow path S → G_i through p, per
             |S − G_i|: bow / (4 s (1 − s)), s = along clipped to 5-95 % (the bow this person
             would have to make to reach G_i from here), and its square
"""

from __future__ import annotations

import math

import numpy as np

from afford.intent.features import V0
from afford.intent.features_scale_free import MIN_SCALE

GATE = 0.3  # the learned part weighs (L/R) / (L/R + GATE): at a movement's start mincost speaks alone
LEARNED_FEATURES = ("cos", "bow_cos", "bow", "bow2", "along", "along2", "bow_along", "d", "rest_d",
                    "prog", "prog2", "rate", "rate2", "prog_rate", "peak_bow", "peak_bow2")


def goal_excess(p: np.ndarray, S: np.ndarray, L: np.ndarray, G: np.ndarray) -> np.ndarray:
    """The minimum-cost excess per step and goal, shape (m, n) [m]."""
    q, r = G - p[:, None, :], G - S[:, None, :]
    return L[:, None] + np.sqrt(np.add.reduce(q * q, axis=-1)) - np.sqrt(np.add.reduce(r * r, axis=-1))


def goal_features(p: np.ndarray, v: np.ndarray, S: np.ndarray, L: np.ndarray,
                  G: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(excess (m, n) [m], the LEARNED_FEATURES as (k, m, n), travelled L / R (m,)).

    The bow's tangent is not formed: the hand's offset from the line S → G_i is orthogonal
    to it, so |tangent|² = |G_i − S|² + f² |offset|² and tangent·v = (G_i − S)·v + f (offset·v)."""
    a = G - S[:, None, :]  # S -> G
    q = G - p[:, None, :]  # p -> G
    r = p - S
    dd = np.add.reduce(a * a, axis=-1)
    d0 = np.sqrt(dd)
    d = np.sqrt(np.add.reduce(q * q, axis=-1))
    vv = np.add.reduce(v * v, axis=-1)[:, None]
    rel2 = np.add.reduce(r * r, axis=-1)[:, None]
    relv = np.add.reduce(r * v, axis=-1)[:, None]
    inv_R = 1.0 / np.maximum(d0.mean(axis=-1, keepdims=True), MIN_SCALE)
    excess = L[:, None] + d - d0
    w = vv / (vv + V0 * V0)
    wu = w / np.maximum(np.sqrt(vv), 1e-12)
    cos = np.einsum("mnk,mk->mn", q, v) * wu / np.maximum(d, 1e-9)
    line = dd > 1e-6
    along = np.where(line, np.einsum("mnk,mk->mn", a, r) / np.maximum(dd, 1e-12), 0.0)
    off2 = np.maximum(rel2 - along * along * dd, 0.0)  # |offset|²
    bow = np.where(line, np.sqrt(off2) / np.maximum(d0, 1e-6), 0.0)
    sc = np.minimum(np.maximum(along, 0.05), 0.95)
    f = (1.0 - 2.0 * sc) / (sc * (1.0 - sc))
    dv = np.einsum("mnk,mk->mn", a, v)
    tangent_v = dv + f * (relv - along * dv)
    bow_cos = tangent_v * wu / np.maximum(np.sqrt(dd + f * f * off2), 1e-12)
    bow_cos = np.where((along > 0.05) & (along < 0.95) & line, bow_cos, cos)
    dr = d * inv_R
    total = np.maximum(L[:, None] + d, 1e-6)
    prog = L[:, None] / total
    rate = np.sqrt(vv) / total
    peak = bow / (4.0 * sc * (1.0 - sc))
    F = np.array([cos, bow_cos, bow, bow * bow, along, along * along, bow * along, dr, (1.0 - w) * dr,
                  prog, prog * prog, rate, rate * rate, prog * rate, peak, peak * peak])
    return excess, F, L * inv_R[:, 0]


def step_scores(p, v, S, L: float, goals, beta: float, wsd, gain: float) -> list[float]:
    """One step's scores, −β excess_i + gain · g · Σ_k wsd_k f_ik, in plain floats.

    The same features as goal_features (a test holds the two together), for the run
    time's single step: with a few objects, numpy's fixed cost per call on arrays of three
    numbers is most of the time, and floats are several times cheaper.
    p, v, S: 3-sequences; goals: a sequence of 3-sequences; wsd: the weights of
    LEARNED_FEATURES, each divided by its feature's scale; gain: the shrinkage λ (the
    learned part counts gain · (L/R) / (L/R + GATE))."""
    px, py, pz = p
    vx, vy, vz = v
    sx, sy, sz = S
    rx, ry, rz = px - sx, py - sy, pz - sz
    vv = vx * vx + vy * vy + vz * vz
    u = math.sqrt(vv)
    w = vv / (vv + V0 * V0)
    wu = w / max(u, 1e-12)
    rel2 = rx * rx + ry * ry + rz * rz
    relv = rx * vx + ry * vy + rz * vz
    w0, w1, w2, w3, w4, w5, w6, w7, w8, w9, w10, w11, w12, w13, w14, w15 = wsd
    rows = []
    total = 0.0
    for gx, gy, gz in goals:
        ax, ay, az = gx - sx, gy - sy, gz - sz  # S -> G
        qx, qy, qz = gx - px, gy - py, gz - pz  # p -> G
        dd = ax * ax + ay * ay + az * az
        d0 = math.sqrt(dd)
        d = math.sqrt(qx * qx + qy * qy + qz * qz)
        total += d0
        cos = (qx * vx + qy * vy + qz * vz) * wu / max(d, 1e-9)
        if dd > 1e-6:
            along = (ax * rx + ay * ry + az * rz) / dd
            off2 = max(rel2 - along * along * dd, 0.0)
            bow = math.sqrt(off2) / d0
        else:
            along = off2 = bow = 0.0
        sc = min(max(along, 0.05), 0.95)
        peak = bow / (4.0 * sc * (1.0 - sc))
        if 0.05 < along < 0.95 and dd > 1e-6:
            f = (1.0 - 2.0 * along) / (along * (1.0 - along))
            dv = ax * vx + ay * vy + az * vz
            bow_cos = (dv + f * (relv - along * dv)) * wu / max(math.sqrt(dd + f * f * off2), 1e-12)
        else:
            bow_cos = cos
        total_i = max(L + d, 1e-6)
        prog = L / total_i
        rate = u / total_i
        rows.append((L + d - d0, w0 * cos + w1 * bow_cos + w2 * bow + w3 * bow * bow + w4 * along
                     + w5 * along * along + w6 * bow * along + w9 * prog + w10 * prog * prog + w11 * rate
                     + w12 * rate * rate + w13 * prog * rate + w14 * peak + w15 * peak * peak, d))
    inv_R = 1.0 / max(total / len(rows), MIN_SCALE)
    tr = L * inv_R
    gain = gain * tr / (tr + GATE)
    dw = (w7 + w8 * (1.0 - w)) * inv_R
    return [gain * (part + dw * d) - beta * ex for ex, part, d in rows]
