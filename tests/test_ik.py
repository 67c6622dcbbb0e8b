"""The differential IK: kinematics, safety of every command, eq. 14, rows, tracking, full solves."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import afford.ik.arm as arm_module
from afford.errors import IKError, InputError
from afford.ik import ArmIK, IKWeights, approach_rotation, centring_gradient, load_arm
from afford.ik.robot import _full_model
from afford.robots import robot_data

SAFE_TOL = 1e-12  # [rad] float slack on the bounds a command must keep


@pytest.fixture(scope="module")
def ik(left_ik) -> ArmIK:
    return left_ik


@pytest.fixture(scope="module")
def ik_right(right_ik) -> ArmIK:
    return right_ik


@pytest.fixture(scope="module")
def ik_paper() -> ArmIK:
    """Position only, as eq. 14."""
    return ArmIK("left", weights=IKWeights(orientation=0.0))


def test_armik_is_an_ik_backend(ik):
    from afford.ik import IKBackend

    assert isinstance(ik, IKBackend)


def random_q(ik: ArmIK, rng) -> np.ndarray:
    return rng.uniform(ik.lower, ik.upper)


def assert_safe(ik: ArmIK, q, q_next, dt):
    assert q_next.shape == (7,) and np.isfinite(q_next).all()
    lo, hi = ik.step_bounds(q, dt)
    dq = q_next - q
    assert np.all(dq >= lo - SAFE_TOL) and np.all(dq <= hi + SAFE_TOL)
    inside = (q >= ik.lower) & (q <= ik.upper)
    assert np.all(q_next[inside] >= ik.lower[inside] - SAFE_TOL)
    assert np.all(q_next[inside] <= ik.upper[inside] + SAFE_TOL)
    assert np.all(np.abs(dq) <= ik.vmax * dt + SAFE_TOL)


def track(ik, q, target, ticks, **kw):
    for _ in range(ticks):
        q = ik.step(q, target, **kw)
    return q


# -- model and kinematics ---------------------------------------------------------------


def test_model_has_seven_arm_joints_with_urdf_limits(ik):
    assert ik.joint_names == ("left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2")
    assert ik.lower.shape == ik.upper.shape == ik.vmax.shape == (7,)
    assert np.all(ik.lower < ik.upper) and np.all(ik.vmax > 0)
    assert ik.upper[1] == pytest.approx(1.047) and ik.vmax[4] == pytest.approx(4.0)


def test_unknown_arm_is_bad_input():
    with pytest.raises(InputError):
        load_arm("middle")


def test_fk_matches_pinocchio_on_the_full_model(ik, ik_right):
    full = _full_model(robot_data("baxter", "left").urdf)
    data = full.createData()
    rng = np.random.default_rng(1)
    for arm in (ik, ik_right):
        fid = full.getFrameId(f"{arm.arm}_gripper")
        for _ in range(20):
            q = random_q(arm, rng)
            q_full = pin.neutral(full)
            for name, value in zip(arm.joint_names, q):
                q_full[full.joints[full.getJointId(name)].idx_q] = value
            pin.framesForwardKinematics(full, data, q_full)
            p, R = arm.fk(q)
            np.testing.assert_allclose(p, data.oMf[fid].translation, atol=1e-12)
            np.testing.assert_allclose(R, data.oMf[fid].rotation, atol=1e-12)


def test_jacobian_matches_finite_differences(ik):
    rng = np.random.default_rng(2)
    h = 1e-6
    for _ in range(20):
        q = random_q(ik, rng)
        J = ik.jacobian(q)
        _p0, R0 = ik.fk(q)
        fd = np.zeros((6, 7))
        for i in range(7):
            dq = np.zeros(7)
            dq[i] = h
            (pp, Rp), (pm, Rm) = ik.fk(q + dq), ik.fk(q - dq)
            fd[:3, i] = (pp - pm) / (2 * h)
            fd[3:, i] = (pin.log3(Rp @ R0.T) - pin.log3(Rm @ R0.T)) / (2 * h)
        np.testing.assert_allclose(J, fd, atol=1e-7)


def test_neutral_postures_are_mid_range_fingers_down_in_front(ik, ik_right):
    for arm, side in ((ik, 1.0), (ik_right, -1.0)):
        q = arm.q_neutral
        assert np.all(q > arm.lower) and np.all(q < arm.upper)
        margin = np.minimum(q - arm.lower, arm.upper - q) / (arm.upper - arm.lower)
        assert margin.min() > 0.1  # every joint at least 10 % of its range from a limit
        p, R = arm.fk(q)
        assert p[0] > 0.5 and side * p[1] > 0.1
        assert R[:, 2] @ [0, 0, -1] > 0.999
        sv = np.linalg.svd(arm.jacobian(q), compute_uv=False)
        assert sv.min() > 0.1  # well away from a singularity


def test_approach_rotation_points_fingers_into_the_object():
    for axis in ([0, 0, 1], [1, 0, 0], [0.3, -0.2, 0.9], [1, 0, 1e-9]):
        R = approach_rotation(np.array(axis, float))
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0)
        np.testing.assert_allclose(R[:, 2], -np.array(axis) / np.linalg.norm(axis), atol=1e-12)


# -- every command is safe ----------------------------------------------------------------

finite = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)
unit = st.floats(0.0, 1.0)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    u=st.lists(unit, min_size=7, max_size=7),
    target=st.one_of(
        st.tuples(st.floats(0.2, 1.2), st.floats(-0.8, 1.0), st.floats(-0.5, 0.8)),
        st.tuples(finite, finite, finite),
    ),
    dt=st.sampled_from([1e-4, 0.001, 0.01, 0.05, 0.5]),
    orient=st.sampled_from(["nominal", "rotation", "axis"]),
    rows=st.integers(0, 12),
    seed=st.integers(0, 2**16),
)
def test_step_keeps_limits_and_is_finite(ik, u, target, dt, orient, rows, seed):
    rng = np.random.default_rng(seed)
    q = ik.lower + np.array(u) * (ik.upper - ik.lower)
    kw = {}
    if orient == "rotation":
        kw["R_target"] = pin.exp3(rng.normal(size=3) * 2)
    elif orient == "axis":
        kw["axis"] = rng.normal(size=3)
    if rows:
        kw["rows"] = (rng.normal(size=(rows, 3)) * 10 ** rng.uniform(-3, 3), rng.normal(size=rows))
    q_next = ik.step(q, np.array(target), dt=dt, **kw)
    assert_safe(ik, q, q_next, dt)


@pytest.mark.parametrize("bad", [dict(p_target=[np.nan, 0, 0]), dict(p_target=[np.inf, 0, 0]),
                                 dict(p_target=[1, 2]), dict(dt=0.0), dict(dt=-1.0), dict(dt=np.nan),
                                 dict(R_target=np.full((3, 3), np.nan)), dict(axis=[0, 0, 0]),
                                 dict(rows=([[np.nan, 0, 0]], [0.0]))])
def test_bad_inputs_hold_safely_and_are_counted(ik, bad):
    q = ik.q_neutral.copy()
    args = dict(p_target=ik.fk(q)[0] + [0.05, 0, 0], dt=0.01) | bad
    before = ik.stats.bad_inputs
    q_next = ik.step(q, **args)
    assert np.isfinite(q_next).all() and ik.stats.bad_inputs == before + 1
    if "rows" not in bad:  # bad rows are dropped, the rest of the tick goes on
        np.testing.assert_array_equal(q_next, q)


def test_non_finite_joint_state_raises(ik):
    with pytest.raises(IKError):
        ik.step(np.full(7, np.nan), [0.6, 0.2, 0.1])


def test_joint_outside_its_range_is_brought_back_at_full_speed(ik):
    q = ik.q_neutral.copy()
    q[3] = ik.upper[3] + 0.5
    q_next = ik.step(q, ik.fk(ik.q_neutral)[0], dt=0.01)
    assert q_next[3] == pytest.approx(q[3] - ik.vmax[3] * 0.01)


def test_a_failed_solve_falls_back_to_the_clipped_dls_step(ik, monkeypatch):
    monkeypatch.setattr(arm_module, "KKT_TOL", -1.0)  # no answer passes the certificate
    q = ik.q_neutral.copy()
    target = ik.fk(q)[0] + [0.002, -0.001, 0.001]
    before = ik.stats.solver_failures
    q_next = ik.step(q, target)
    assert ik.stats.solver_failures == before + 1
    assert_safe(ik, q, q_next, 0.01)
    assert np.linalg.norm(ik.fk(q_next)[0] - target) < 0.3 * np.linalg.norm(ik.fk(q)[0] - target)


def test_every_plugin_failure_is_caught_not_raised():
    weak = ArmIK("left", weights=IKWeights(centring=0.0, orientation=0.0, error_damping=0.0))  # singular H: daqp fails
    q = weak.q_neutral.copy()
    target = weak.fk(q)[0] + [0.01, 0, 0]
    q_next = weak.step(q, target)
    assert_safe(weak, q, q_next, 0.01)
    assert weak.stats.solver_failures == 1  # the certificate, not the plugin's flag, caught it
    assert np.linalg.norm(weak.fk(q_next)[0] - target) < 0.01  # the fallback still moves


# -- what a step does -----------------------------------------------------------------------


def test_step_towards_a_nearby_target_reduces_the_error(ik):
    rng = np.random.default_rng(3)
    for _ in range(30):
        q = ik.q_neutral + rng.uniform(-0.3, 0.3, 7)
        p, _ = ik.fk(q)
        target = p + rng.normal(size=3) * 0.003  # within a tick at the speed limits
        q_next = ik.step(q, target)
        assert np.linalg.norm(ik.fk(q_next)[0] - target) < 0.5 * np.linalg.norm(p - target)


def test_step_agrees_with_eq14_where_no_bound_is_active(ik_paper):
    """The QP's step is the damped form of eq. 14; its gap to eq. 14 is exactly
    V diag(ε/(σ(σ²+ε))) Uᵀ (e - J z), ε = w_c/w_p, bounded by ε/σ_min³ |e - J z|."""
    ik = ik_paper
    eps = ik.weights.centring / ik.weights.position
    rng = np.random.default_rng(4)
    checked = 0
    for _ in range(40):
        q = ik.q_neutral + rng.uniform(-0.4, 0.4, 7)
        p, _ = ik.fk(q)
        e = rng.normal(size=3) * 0.002
        dt = 0.01
        dq = ik.step(q, p + e, dt=dt) - q
        lo, hi = ik.step_bounds(q, dt)
        if np.any(np.isclose(dq, lo, atol=1e-12)) or np.any(np.isclose(dq, hi, atol=1e-12)):
            continue  # a bound is active: eq. 14 does not apply
        J = ik.jacobian(q)[:3]
        z = -ik.weights.centring_gain * dt * centring_gradient(q, ik.lower, ik.upper)
        J_pinv = np.linalg.pinv(J)
        eq14 = J_pinv @ e + (np.eye(7) - J_pinv @ J) @ z
        U, S, Vt = np.linalg.svd(J, full_matrices=False)
        gap = Vt.T @ ((eps / (S * (S**2 + eps))) * (U.T @ (e - J @ z)))
        np.testing.assert_allclose(dq, eq14 - gap, atol=1e-10)
        assert np.linalg.norm(dq - eq14) <= eps / S.min() ** 3 * np.linalg.norm(e - J @ z) + 1e-12
        # The null-space part is the paper's: the projection of z onto J's null space.
        N = np.eye(7) - J_pinv @ J
        np.testing.assert_allclose(N @ dq, N @ z, atol=1e-10 + 10 * eps / S.min() ** 2 * np.linalg.norm(e))
        checked += 1
    assert checked >= 20


def test_centring_lowers_H_while_holding_the_position(ik_paper):
    from afford.ik import centring_cost

    ik = ik_paper
    q = ik.q_neutral + np.array([0.4, -0.3, 0.5, 0.3, -0.4, 0.3, 0.6])
    p0, _ = ik.fk(q)
    q_end = track(ik, q, p0, 300)
    assert centring_cost(q_end, ik.lower, ik.upper) < centring_cost(q, ik.lower, ik.upper) - 0.005
    assert np.linalg.norm(ik.fk(q_end)[0] - p0) < 1e-5


def test_rows_keep_the_gripper_in_the_half_space(ik):
    q = ik.q_neutral.copy()
    p0, _ = ik.fk(q)
    # Half-space x <= p0.x + 0.03 and z >= p0.z - 0.02; the target lies beyond both.
    A = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -2.0]])
    b = np.array([p0[0] + 0.03, -2.0 * (p0[2] - 0.02)])
    target = p0 + [0.15, 0.05, -0.1]
    q = track(ik, q, target, 300, rows=(A, b))
    p, _ = ik.fk(q)
    assert np.all(A @ p <= b + 1e-6)
    assert p[0] == pytest.approx(b[0], abs=1e-4) and p[1] == pytest.approx(target[1], abs=1e-3)


def test_full_orientation_target_is_reached(ik):
    q = ik.q_neutral.copy()
    p0, R0 = ik.fk(q)
    R_t = pin.exp3(np.array([0.0, 0.0, 0.4])) @ R0
    q = track(ik, q, p0, 400, R_target=R_t)
    p, R = ik.fk(q)
    assert np.linalg.norm(pin.log3(R_t @ R.T)) < 1e-3 and np.linalg.norm(p - p0) < 1e-4


def test_approach_axis_is_followed(ik):
    axis = np.array([-1.0, 0.0, 1.0]) / np.sqrt(2)  # from above, on the robot's side of the object
    q = ik.q_neutral.copy()
    p0, _ = ik.fk(q)
    q = track(ik, q, p0, 400, axis=axis)
    _, R = ik.fk(q)
    assert R[:, 2] @ -axis > 0.999


@pytest.mark.parametrize("arm", ["left", "right"])
def test_table_targets_are_reachable_fingers_down(arm, ik, ik_right):
    """The paper's scene: objects at x 0.6-0.8, z -0.05, on the arm's own side."""
    a = ik if arm == "left" else ik_right
    s = 1.0 if arm == "left" else -1.0
    for x, y in ((0.6, 0.35), (0.8, 0.3), (0.7, 0.0), (0.6, -0.1), (0.8, 0.1)):
        target = np.array([x, s * y, -0.05])
        q = track(a, a.q_neutral.copy(), target, 400)
        p, R = a.fk(q)
        assert np.linalg.norm(p - target) < 1e-4, (x, y)
        assert R[:, 2] @ [0, 0, -1] > 0.999


def min_jerk(a, b, n):
    s = np.linspace(0, 1, n)[:, None]
    return a + (b - a) * (10 * s**3 - 15 * s**4 + 6 * s**5)


def test_tracking_a_pick_and_place_at_100_hz(ik):
    """Above the pick, down, up, across, down, up: 1 s minimum-jerk segments at 100 Hz."""
    pick, place = np.array([0.7, 0.3, -0.05]), np.array([0.65, 0.0, -0.05])
    up = np.array([0, 0, 0.2])
    start = ik.fk(ik.q_neutral)[0]
    waypoints = [start, pick + up, pick, pick + up, place + up, place, place + up]
    path = np.vstack([min_jerk(a, b, 100) for a, b in zip(waypoints, waypoints[1:])])
    q, errors = ik.q_neutral.copy(), []
    for ref in path:
        q_next = ik.step(q, ref, dt=0.01)
        assert_safe(ik, q, q_next, 0.01)
        q = q_next
        errors.append(np.linalg.norm(ik.fk(q)[0] - ref))
    errors = np.array(errors)
    print(f"tracking: median {np.median(errors) * 1e3:.3f} mm, p95 {np.percentile(errors, 95) * 1e3:.3f} mm")
    assert np.median(errors) < 2e-3 and np.percentile(errors, 95) < 20e-3


def test_right_arm_tracks_and_mirrors_the_left(ik, ik_right):
    p_left, _ = ik.fk(ik.q_neutral)
    p_right, _ = ik_right.fk(ik_right.q_neutral)
    np.testing.assert_allclose(p_right, p_left * [1, -1, 1], atol=1e-9)
    target = p_right + [0.05, -0.05, -0.05]
    q = track(ik_right, ik_right.q_neutral.copy(), target, 200)
    assert np.linalg.norm(ik_right.fk(q)[0] - target) < 1e-5


# -- full solves ----------------------------------------------------------------------------


def test_solve_reaches_random_reachable_poses(ik):
    rng = np.random.default_rng(5)
    for _ in range(10):
        p, R = ik.fk(random_q(ik, rng))
        res = ik.solve(p, R, timeout=1.0)  # no wall-clock cut: the test must not depend on load
        assert res.success and res.error < 1e-5 and res.rotation_error < 1e-5
        p_got, _R_got = ik.fk(res.q)
        assert np.linalg.norm(p_got - p) < 1e-5
        assert np.all(res.q >= ik.lower) and np.all(res.q <= ik.upper)


def test_solve_position_only_and_unreachable(ik):
    res = ik.solve([0.7, 0.3, 0.0], timeout=1.0)
    assert res.success and np.linalg.norm(ik.fk(res.q)[0] - [0.7, 0.3, 0.0]) < 1e-5
    far = ik.solve([3.0, 3.0, 3.0], max_restarts=2)
    assert not far.success and far.error > 1.0 and np.isfinite(far.q).all()


def test_sx_chain_matches_pinocchio(ik, ik_right):
    from afford.ik.chain import as_numpy_check

    rng = np.random.default_rng(6)
    for arm in (ik, ik_right):
        for _ in range(5):
            q = random_q(arm, rng)
            p, R, J = as_numpy_check(arm.model.model, arm.model.frame_id, q)
            p_ref, R_ref = arm.fk(q)
            np.testing.assert_allclose(p, p_ref, atol=1e-12)
            np.testing.assert_allclose(R, R_ref, atol=1e-12)
            np.testing.assert_allclose(J, arm.jacobian(q), atol=1e-12)


def test_last_step_info_reports_status_and_active_bounds():
    ik = ArmIK("left", keep_info=True)
    q = ik.q_neutral.copy()
    ik.step(q, ik.fk(q)[0] + [0.3, 0, 0])  # far: the speed bounds saturate
    info = ik.last_step_info
    assert info["status"] == "ok" and info["kkt"] <= 1e-8
    assert len(info["active_lower"]) + len(info["active_upper"]) > 0
    ik.step(q, [np.nan, 0, 0])
    assert ik.last_step_info["status"] == "fallback"
    ik.step(q, ik.fk(q)[0])
    assert ik.last_step_info["status"] == "ok"


def test_bench_section_reports_the_interface_keys():
    from afford.bench import ik_timing as bench_ik

    result = bench_ik.run(quick=True)
    for key in ("ik_step_us", "pink_step_us", "pink_ratio", "ik_solve", "trac_ik_reference"):
        assert key in result
    assert result["ik_step_us"]["p50"] > 0 and result["ik_step_us"]["p99"] >= result["ik_step_us"]["p50"]
    for mode in ("position", "pose"):
        r = result["ik_solve"][mode]
        assert 0.0 <= r["success"] <= 1.0 and r["mean_ms"] > 0 and r["mean_iterations"] > 0
    assert "restarts" in result["ik_solve"]["pose"]
    assert (result["pink_step_us"] is None) == (result["pink_ratio"] is None)
    assert result["ik_tracking"]["limit_violations"] == 0
    rows = bench_ik.table(result)
    assert rows and all(isinstance(a, str) and isinstance(b, str) for a, b in rows)


def test_sx_rotation_log_matches_pinocchio_up_to_pi():
    import casadi as ca

    from afford.ik.chain import rotation_log

    Rs = ca.SX.sym("R", 3, 3)
    log = ca.Function("log", [Rs], list(rotation_log(Rs)))
    rng = np.random.default_rng(8)
    for angle in (0.0, 1e-9, 1e-4, 0.5, 2.0, 3.0, np.pi - 1e-5, np.pi - 1e-8, np.pi):
        for _ in range(5):
            axis = rng.normal(size=3)
            w = axis / np.linalg.norm(axis) * angle
            R = pin.exp3(w)
            v, theta = (np.array(x.full()).ravel() for x in log(R))
            ref = pin.log3(R)
            assert theta[0] == pytest.approx(np.linalg.norm(ref), abs=1e-7)
            if angle < np.pi - 1e-6:
                np.testing.assert_allclose(v, ref, atol=1e-7)
            else:  # at π the sign of the axis is a free choice
                assert min(np.linalg.norm(v - ref), np.linalg.norm(v + ref)) < 1e-4
                np.testing.assert_allclose(pin.exp3(v), R, atol=1e-6)


def test_the_qps_box_is_the_command_limits_step_box(ik):
    from afford.command_limits import step_box

    rng = np.random.default_rng(7)
    prep = ik._qp(0).prep
    for _ in range(20):
        q = rng.uniform(ik.lower - 0.2, ik.upper + 0.2)  # some joints beyond their limits
        dt = float(rng.uniform(0.001, 0.05))
        d = prep(q=q, dt=dt)
        lo, hi = step_box(ik.lower, ik.upper, ik.vmax, q, dt)
        assert np.allclose(np.asarray(d["lo"]).ravel(), lo, rtol=0, atol=1e-15)
        assert np.allclose(np.asarray(d["hi"]).ravel(), hi, rtol=0, atol=1e-15)


def test_the_supervisor_tick_runs_the_kinematics_once(ik, monkeypatch):
    """The pose of a tick's command is the next tick's linearisation point: computed once, reused
    bit for bit (a fresh computation gives the same step)."""
    import afford.ik.kinematics as kinematics
    from afford.runtime import Supervisor

    calls = []
    for name in ("computeFrameJacobian", "forwardKinematics"):  # each runs the whole chain
        real = getattr(kinematics.pin, name)
        monkeypatch.setattr(kinematics.pin, name, lambda *a, real=real: calls.append(1) or real(*a))
    sup = Supervisor("scenes/kitchen.yaml", ik=ik)
    calls.clear()
    for k in range(20):
        r = sup.step(k * 0.01, sup.ee + [0.002 * k, 0.0, 0.0], 0.0)
    assert len(calls) == 20
    p = np.array(r.ee)
    reused = ik.step(r.q, p + [0.01, 0.0, 0.0])
    ik.kin._at = None  # forget the kept answer: computed afresh
    assert np.array_equal(ik.step(r.q, p + [0.01, 0.0, 0.0]), reused) and len(calls) == 21
