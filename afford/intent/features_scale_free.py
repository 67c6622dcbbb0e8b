"""Per-object features that carry no person's scale or speed (the default model's).

A model that sees metres and metres per second learns how far and how fast the people it
was trained on reach. Here every length is divided by the reach's own scale R = the mean
distance from the movement's start S to the objects (at least 5 cm), the velocity enters
only as a direction, and the running mean
of the heading is taken over path length (k = ΔL / (ΔL + 0.1 R)), not time, so it is the
same for a fast and a slow reach. The velocity's direction is still shrunk at low speed
(w = |v|² / (|v|² + V0²), features.eq5): that is the tracker's noise, not the person.

Per object i (n objects; "_rel" = the contrast with the best other object):

  cos, cos_rel           w cos θ_i, the velocity's heading at i
  d, d_rel               d_i / R
  excess, excess_rel     (L + d_i − |S − g_i|) / R, the minimum-cost predictor's cost
  excess_norm, _rel      excess / (L + 0.05 R): the same per unit of path
  progress               (|S − g_i| − d_i) / |S − g_i|
  disp_cos, disp_rel     cos of the angle between the displacement Q − S and S → g_i, shrunk
                         while the displacement is within the noise (|Q − S|² / (|Q − S|² + DISP0²))
  miss, miss_rel         w sin θ_i: how far the velocity ray passes from i, per unit of d_i
  heading, heading_rel   running mean of cos over path length
  ahead, ahead_rel       the excess at the hand moved 0.1 R along its heading, / R
  bow_cos, bow_rel       w cos between the velocity and a single-bow path S → g_i through Q
  logp                   log softmax_i(−BETA_R · excess_i): min-cost's goal log-likelihood
                         (the default model adds its learned score to this one)
  travelled              L / R (the same for every i: context for the hidden units)

With a direction fit (FEATURES_SCALE_FREE_FIT: the kinematics is a FittedKinematics):

  fit_cos, fit_rel       cos between the fitted direction and the fitted start → g_i, shrunk by
                         the fit's signal-to-noise (κ / (κ + 1))
  fit_logp               the fit's goal log-likelihood (direction_fit.fit_evidence)
  fit_kappa              its concentration κ / (κ + 1) (the same for every i)

Left out on purpose: the speed relative to the movement's peak so far, a personal speed
profile; it can teach "slowing down means arriving", which is wrong for a person who
hesitates mid-reach.
"""

from __future__ import annotations

import math

import numpy as np

from afford.intent.direction_fit import FittedKinematics, fit_evidence
from afford.intent.features import V0, Kinematics, _bow_cos, eq5

FEATURES_SCALE_FREE = (
    "cos", "cos_rel", "d", "d_rel", "excess", "excess_rel", "excess_norm", "excess_norm_rel",
    "progress", "disp_cos", "disp_rel", "miss", "miss_rel", "heading", "heading_rel",
    "ahead", "ahead_rel", "bow_cos", "bow_rel", "logp", "travelled",
)
# with the direction fitted over the recent samples (direction_fit: the tracking noise averaged)
FEATURES_SCALE_FREE_FIT = FEATURES_SCALE_FREE + ("fit_cos", "fit_rel", "fit_logp", "fit_kappa")
MIN_SCALE = 0.05  # [m] smallest reach scale R
DISP0 = 0.015  # [m] displacement within the tracking noise
HEADING_PATH = 0.1  # x R: path length over which the heading is averaged
AHEAD = 0.1  # x R: look-ahead along the heading
BETA_R = 8.0  # rationality of the logp feature per unit of R


class ScaleFreeState:
    """What the features keep between scoring steps of one stream."""

    def __init__(self) -> None:
        self.heading: np.ndarray | None = None
        self.path = 0.0
        self._start_key: tuple[bytes, bytes] | None = None
        self._start: tuple[np.ndarray, np.ndarray, np.ndarray, float] | None = None

    def from_start(self, objects: np.ndarray, S: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
        """(S → each object, its squared length, its length, the reach's scale R): the same
        at every step of a movement (S moves only while the hand rests), so kept until the
        objects or S change."""
        key = (objects.tobytes(), S.tobytes())
        if key != self._start_key or self._start is None:
            d0v = objects - S
            dd = np.add.reduce(d0v * d0v, axis=1)
            d0 = np.sqrt(dd)
            self._start_key = key
            self._start = (d0v, dd, d0, max(float(d0.sum()) / len(d0), MIN_SCALE))  # R: the mean
        return self._start


def scale_free_features(kin: Kinematics, objects: np.ndarray, state: ScaleFreeState) -> np.ndarray:
    """The rows of FEATURES_SCALE_FREE for each object, shape (n, len(FEATURES_SCALE_FREE))."""
    p, v, S = kin.pos, kin.vel, kin.start
    d, _, theta = eq5(p, v, objects)
    d0v, dd, d0, R = state.from_start(objects, S)
    u = math.sqrt(float(v @ v))
    w = u * u / (u * u + V0 * V0)
    cos = np.cos(theta)
    L = kin.path
    new_movement = state.path - 1e-9 > L  # the path restarted: a new movement from a new S
    dl = max(L - state.path, 0.0)
    state.path = L
    if state.heading is None or len(state.heading) != len(d) or new_movement:
        state.heading = cos.copy()
    else:
        k = dl / (dl + HEADING_PATH * R) if dl > 0 else 0.0
        state.heading = state.heading + k * (cos - state.heading)
    heading = state.heading
    excess = (L + d - d0) / R
    disp = p - S
    r2 = float(disp @ disp)
    shrink = r2 / (r2 + DISP0 * DISP0)
    disp_cos = shrink * (d0v @ disp) / np.maximum(d0 * math.sqrt(max(r2, 1e-24)), 1e-12)
    step = AHEAD * R * w
    q = p + (step / u) * v if u > 0 else p
    av = objects - q
    ahead = (L + step + np.sqrt(np.add.reduce(av * av, axis=1)) - d0) / R  # row norms, no einsum wrapper
    bc = _bow_cos(p, v, S, objects, u, w, d0v, dd)
    bow = np.where(np.isnan(bc), cos, bc)
    z = -BETA_R * excess
    z = z - z.max()
    logp = z - math.log(float(np.exp(z).sum()))
    norm = excess / (L / R + 0.05)
    miss = w * np.sin(theta)
    cols = [cos, cos.max() - cos, d / R, (d - d.min()) / R, excess, excess - excess.min(),
            norm, norm - norm.min(), (d0 - d) / np.maximum(d0, 1e-3), disp_cos,
            disp_cos.max() - disp_cos, miss, miss - miss.min(), heading, heading.max() - heading,
            ahead, ahead - ahead.min(), bow, bow.max() - bow, logp, np.full(len(d), L / R)]
    if isinstance(kin, FittedKinematics):
        fc, flp, kappa = fit_evidence(kin.direction.fit(), objects)
        sh = kappa / (kappa + 1.0)
        fc = sh * fc
        cols += [fc, fc.max() - fc, flp, np.full(len(d), sh)]
    # one array of the columns, transposed: a view, cheaper than stacking them along axis 1
    return np.array(cols).T
