"""Per-object features of the hand's motion: the paper's eq. 5, and the history they need.

Eq. 5, per object i: d_i = |x_Oi − x_R| [m], ḋ_i = −v_R · s_i [m/s] with the line of sight
s_i = (x_Oi − x_R)/d_i, and θ_i = acos(v_R · s_i / |v_R|) [rad].

θ at low speed: the direction of a near-zero velocity estimate is noise, so cos θ is shrunk
towards 0 (θ towards π/2, "no information") by w = |v|² / (|v|² + v0²): θ = acos(w cos θ).
A stationary hand has θ_i = π/2 and ḋ_i = 0 for every object. An object at the hand
(d_i = 0) has no line of sight: ḋ_i = 0, θ_i = π/2.

`Kinematics` keeps what the history features need: the filtered hand (velocity.HandFilter),
the rest point S where the current movement started, and the path length L since then.
S is a running mean of the hand while it rests (speed is too noisy to tell rest from
motion with Kinect noise; displacement is not): the hand moves once it leaves REST_RADIUS
of that mean, and comes to a new rest once it has stayed within REST_RADIUS for REST_TIME.
At such a new rest S and L keep describing the movement that ended there (so a hand resting
at its goal still points at it) until the hand leaves the rest for its next movement.
"""

from __future__ import annotations

import math

import numpy as np

from afford.intent.velocity import FilterParams, HandFilter

V0 = 0.05  # [m/s] speed below which a velocity's direction is mostly noise (filter σ_v at rest)
REST_RADIUS = 0.025  # [m] the hand rests while it stays this close to where it rests ...
REST_TIME = 0.4  # [s] ... and comes to a new rest once it has stayed this long within it
REST_TAU = 0.3  # [s] time constant of the running mean that places the rest point S


def eq5(p: np.ndarray, v: np.ndarray, objects: np.ndarray, v0: float = V0):
    """The paper's eq. 5 features for a hand at p [m] moving at v [m/s].

    Args:
        p: hand position, shape (3,) [m].
        v: hand velocity, shape (3,) [m/s].
        objects: object positions, shape (n, 3) [m].
        v0: speed scale of the low-speed definition of θ [m/s].

    Returns:
        (d [m], ddot [m/s], theta [rad]), each of shape (n,).
    """
    diff = objects - p
    d = np.sqrt(np.einsum("ij,ij->i", diff, diff))
    safe = np.where(d > 1e-9, d, 1.0)
    s = diff / safe[:, None]
    s[d <= 1e-9] = 0.0
    vs = s @ v
    ddot = -vs
    u2 = float(v @ v)
    if u2 <= 0.0:
        return d, ddot, np.full(len(d), math.pi / 2)
    w = u2 / (u2 + v0 * v0)
    cos = np.clip(w * vs / math.sqrt(u2), -1.0, 1.0)
    return d, ddot, np.arccos(cos)


class Kinematics:
    """The hand's filtered state and its current movement's start (S) and path length (L)."""

    def __init__(self, params: FilterParams | None = None):
        self.filter = HandFilter(params)
        self.reset()

    def reset(self) -> None:
        self.filter.reset()
        self.start = np.zeros(3)
        self.path = 0.0  # [m] travelled since S
        self.resting = True
        self.settled = False  # resting after a movement: S and L still describe that movement
        self._anchor = [0.0, 0.0, 0.0]  # running mean of the resting hand: S while it rests
        self._cand = [0.0, 0.0, 0.0]  # where the hand may be coming to rest
        self._cand_since = 0.0

    def update(self, t: float, x) -> None:
        # plain floats: this runs on every sample, and 3-vectors are cheaper without numpy
        f = self.filter
        t_prev = f.t
        f.update(t, x)
        p = f.pos
        if f.t is None:  # nothing usable yet
            return
        if f.restarted:  # (re)started: the hand is the start
            self._anchor, self._cand, self._cand_since = list(p), list(p), t
            self.start, self.path, self.resting, self.settled = np.array(p), 0.0, True, False
            return
        if f.t != t:  # the filter ignored this sample (not finite, or not after the last)
            return
        dt = t - t_prev  # type: ignore[operator]  # set with the first sample, returned above
        k = dt / (REST_TAU + dt)
        c = self._cand
        if _dist(p, c) > REST_RADIUS:
            self._cand, self._cand_since = list(p), t
        else:
            self._cand = [c[i] + k * (p[i] - c[i]) for i in range(3)]
        if self.resting:
            a = self._anchor
            if _dist(p, a) > REST_RADIUS:
                self.resting = self.settled = False  # the movement starts from the rest's mean
            else:
                self._anchor = a = [a[i] + k * (p[i] - a[i]) for i in range(3)]
            if not self.settled:
                self.start = np.array(a)
                self.path = _dist(p, a)
            return
        self.path += f.speed * dt
        if t - self._cand_since >= REST_TIME:  # stayed within REST_RADIUS: a new rest
            # S and L stay those of the movement that just ended (a hand resting at its goal
            # still says where it went) until the next movement leaves this rest
            self._anchor = list(self._cand)
            self.resting = self.settled = True

    @property
    def pos(self) -> np.ndarray:
        return np.array(self.filter.pos)

    @property
    def vel(self) -> np.ndarray:
        return np.array(self.filter.vel)


def _dist(a, b) -> float:
    return math.sqrt((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2 + (a[2] - b[2]) ** 2)


# Names of the default model's per-object features, in order (see object_features).
FEATURES = (
    "cos", "ddot", "d", "d_rel", "excess", "excess_rel", "excess_norm", "progress",
    "miss", "miss_rel", "cos_rel", "heading", "heading_rel", "speed", "ahead", "ahead_rel",
    "bow_cos", "bow_rel",
)
COL = {name: i for i, name in enumerate(FEATURES)}  # column of each feature, by its name
AHEAD = 0.2  # [s] look-ahead of the extrapolated excess (about the filter's lag and more)


def object_features(kin: Kinematics, objects: np.ndarray, heading: np.ndarray | None = None,
                    k: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Per-object features for the default model, shape (n, len(FEATURES)), and the heading.

    Each row depends only on that object and the hand, plus contrasts with the best other
    object (so one scorer, shared by all objects, sees the competition):

    cos: w cos θ_i; ddot: ḋ_i [m/s]; d: d_i [m]; d_rel: d_i − min d [m];
    excess: L + d_i − |S − x_Oi| [m], the extra length of going to i via the hand (the
    minimum-cost predictor's cost); excess_rel: minus the smallest; excess_norm: excess /
    (L + 2 cm); progress: (|S − x_Oi| − d_i) / |S − x_Oi|; miss: w d_i sin θ_i [m], how far
    the velocity ray passes from i; miss_rel; cos_rel: max cos − cos_i; heading: the running
    mean of cos, heading ← heading + k (cos − heading) (kept by the caller: pass None, or
    the previous heading and the step's k = dt/(τ + dt)); heading_rel; speed: |v| [m/s];
    ahead: the excess at the hand extrapolated AHEAD seconds along its velocity [m]
    (the path bends towards the goal, so the velocity points at it better than the
    displacement from S does); ahead_rel; bow_cos: w cos of the angle between the velocity
    and the velocity a single-bow path from S to i through the hand would have now (a
    parabola S + s Δ + 4 h s (1 − s) n: at progress s its tangent is Δ + b (1 − 2s)/(s(1 − s))
    with b the hand's offset from the line S→i), cos θ_i where s is outside (0.05, 0.95);
    bow_rel: max − it.
    """
    p, v = kin.pos, kin.vel
    d, ddot, theta = eq5(p, v, objects)
    u = math.sqrt(float(v @ v))
    w = u * u / (u * u + V0 * V0)
    cos = np.cos(theta)
    heading = cos.copy() if heading is None or len(heading) != len(d) else heading + k * (cos - heading)
    d0v = objects - kin.start
    d0 = np.sqrt(np.einsum("ij,ij->i", d0v, d0v))
    excess = kin.path + d - d0
    miss = w * d * np.sin(theta)
    out = np.empty((len(d), len(FEATURES)))
    out[:, COL["cos"]] = cos
    out[:, COL["ddot"]] = ddot
    out[:, COL["d"]] = d
    out[:, COL["d_rel"]] = d - d.min()
    out[:, COL["excess"]] = excess
    out[:, COL["excess_rel"]] = excess - excess.min()
    out[:, COL["excess_norm"]] = excess / (kin.path + 0.02)
    out[:, COL["progress"]] = (d0 - d) / np.maximum(d0, 1e-3)
    out[:, COL["miss"]] = miss
    out[:, COL["miss_rel"]] = miss - miss.min()
    out[:, COL["cos_rel"]] = cos.max() - cos
    out[:, COL["heading"]] = heading
    out[:, COL["heading_rel"]] = heading.max() - heading
    out[:, COL["speed"]] = u
    av = objects - (p + AHEAD * v)
    ahead = kin.path + u * AHEAD + np.sqrt(np.einsum("ij,ij->i", av, av)) - d0
    out[:, COL["ahead"]] = ahead
    out[:, COL["ahead_rel"]] = ahead - ahead.min()
    bc = _bow_cos(p, v, kin.start, objects, u, w)
    out[:, COL["bow_cos"]] = np.where(np.isnan(bc), cos, bc)
    out[:, COL["bow_rel"]] = out[:, COL["bow_cos"]].max() - out[:, COL["bow_cos"]]
    return out, heading


def _bow_cos(p, v, start, objects, u, w, delta=None, dd=None):
    """cos between v and the tangent of the single-bow path S -> object through p (NaN: none);
    delta = objects − start and dd its squared row lengths, if the caller has them."""
    if delta is None or dd is None:
        delta = objects - start
        dd = np.add.reduce(delta * delta, axis=1)
    rel = p - start
    s = (delta @ rel) / np.maximum(dd, 1e-12)
    b = rel[None, :] - s[:, None] * delta
    ok = (s > 0.05) & (s < 0.95) & (dd > 1e-6) & (u > 0)
    sc = np.clip(s, 0.05, 0.95)
    tangent = delta + b * ((1 - 2 * sc) / (sc * (1 - sc)))[:, None]
    tn = np.sqrt(np.add.reduce(tangent * tangent, axis=1))
    c = w * (tangent @ v) / np.maximum(tn * max(u, 1e-12), 1e-12)
    return np.where(ok, c, np.nan)
