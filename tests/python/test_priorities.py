"""quatasc.controller: priorities and redundancy criteria from Python (ControllerSettings.priority_levels
and .redundancy, Controller.set_priority): a priority-1 task is met exactly whatever a criterion asks, and
a criterion changes qdot only in the null space of the task rows."""
import numpy as np
import pytest

from conftest import TASK
from quatasc.controller import Controller, ControllerSettings

LEVEL1 = ["x", "y", "z"]  # the tip position
LEVEL2 = ["wx", "wy"]  # the tilt; wz (the spin about the button axis, the redundancy) stays free


def settings(levels=2, redundancy=()):
    s = ControllerSettings()
    s.priority_levels = levels
    s.redundancy = list(redundancy)
    return s


def controller(s, q=None):
    """The e-stop task file's controller holding where it is, x moved 1 cm, wz free, wx and wy on level 2."""
    c = Controller(str(TASK), settings=s)
    q = c.initial_q if q is None else q
    assert c.measure(q, np.zeros(6))
    for name in c.output_names:
        c.set_mode(name, "position")
        c.set_gains(name, 2.0, 0.0)
    c.set_mode("wz", "free")
    c.hold_current()
    c.set_position_reference("x", c.y[0] + 0.01)
    if s.priority_levels >= 2:
        for name in LEVEL2:
            c.set_priority(name, 2)
    return c


def rows(c, names):
    i = [c.output_names.index(n) for n in names]
    return c.A[i], c.ydot_d[i]


def test_settings_take_levels_and_criteria():
    s = settings(3, [{"criterion": "posture", "weight": 2.0, "gain": 5.0, "target": np.zeros(6)},
                     {"criterion": "joint_limits"}])
    assert s.priority_levels == 3
    got = s.redundancy
    assert [t["criterion"] for t in got] == ["posture", "joint_limits"]
    assert got[0]["weight"] == 2.0 and got[0]["gain"] == 5.0
    np.testing.assert_array_equal(got[0]["target"], np.zeros(6))
    assert got[1]["weight"] == 1.0 and got[1]["gain"] == 1.0 and "target" not in got[1]
    c = controller(s)
    assert [c.priority(n) for n in c.output_names] == [1, 1, 1, 2, 2, 1]
    step = c.update(c.initial_q, np.zeros(6))
    assert step.qp_status == "solved" and not step.fallback
    assert step.level_residuals.shape == (3,)
    h = c.hierarchy
    assert h["levels"] == 3 and h["level_solve_us"].shape == (4,)
    assert h["null_space_path"] or h["qp_solves"] > 0


@pytest.mark.parametrize("weight", [1e-3, 1.0, 1e3])
def test_priority_one_is_met_exactly_whatever_a_criterion_asks(weight):
    rng = np.random.default_rng(15)
    for trial in range(4):
        target = rng.uniform(-1.5, 1.5, 6)  # anywhere, far from where the robot is
        c = controller(settings(2, [{"criterion": "posture", "weight": weight, "gain": 5.0, "target": target}]))
        step = c.update(c.initial_q, np.zeros(6))
        assert step.qp_status == "solved" and not step.fallback, (weight, trial)
        A1, b1 = rows(c, LEVEL1)
        assert np.abs(b1).max() > 1e-3  # the level asks for motion
        np.testing.assert_allclose(A1 @ step.qdot, b1, rtol=0, atol=1e-9 * max(1.0, np.abs(b1).max()))
        assert step.level_residuals[0] <= 1e-18


def test_a_criterion_changes_qdot_only_in_the_null_space_of_the_task():
    # Away from initial_q, where joints 1, 4 and 6 (those of the free spin) sit at mid-range and
    # joint_limits' gradient has no component in the null space.
    q = Controller(str(TASK)).initial_q + np.array([0.5, 0.0, 0.0, 0.3, 0.0, 2.0])
    target = q + np.array([0.3, -0.2, 0.2, 0.4, -0.3, 0.5])
    plain = controller(settings(2), q)
    a = plain.update(q, np.zeros(6)).qdot.copy()
    A, ydot = rows(plain, LEVEL1 + LEVEL2)
    np.testing.assert_allclose(A @ a, ydot, atol=1e-9)
    for criterion, gain in (("posture", 2.0), ("joint_limits", 1.0), ("manipulability", 5.0)):
        term = {"criterion": criterion, "weight": 1.0, "gain": gain}
        if criterion == "posture":
            term["target"] = target
        c = controller(settings(2, [term]), q)
        b = c.update(q, np.zeros(6)).qdot.copy()
        np.testing.assert_allclose(A @ b, ydot, atol=1e-9, err_msg=criterion)
        d = b - a
        assert np.linalg.norm(d) > 1e-4, criterion  # the criterion moves the robot ...
        np.testing.assert_allclose(A @ d, 0.0, atol=1e-9, err_msg=criterion)  # ... only where the task leaves it free
        if criterion == "posture":
            assert d @ (target - q) > 0.0  # towards its target
        if criterion == "joint_limits":
            assert d[5] < 0.0  # joint 6, the free spin's largest part, back towards mid-range


def test_two_levels_that_do_not_conflict_answer_as_one_level():
    # Five independent rows on six joints: level 2 is met in the null space of level 1, so the
    # answer is the single level's (the lexicographic optimum and the weighted least norm agree).
    single = controller(settings(1))
    two = controller(settings(2))
    q0 = single.initial_q
    np.testing.assert_allclose(two.update(q0, np.zeros(6)).qdot, single.update(q0, np.zeros(6)).qdot, atol=1e-9)
    assert two.last_step.level_residuals.shape == (2,)
    np.testing.assert_allclose(two.last_step.level_residuals, 0.0, atol=1e-18)


def test_a_lower_level_gives_way_when_the_velocity_bounds_bind():
    # x asked to move 5 m in one go (ydot_d = 10 m/s): the joint velocity bounds (level 0) make
    # it impossible. With the tip position on level 1, the tilt on level 2, the position's
    # residual is the least the bounds allow and the tilt gives way; with every output on one
    # level, the two share the residual.
    def run(levels):
        c = controller(settings(levels))
        c.set_position_reference("x", c.y[0] + 5.0)
        step = c.update(c.initial_q, np.zeros(6))
        assert step.qp_status == "solved" and not step.fallback
        A1, b1 = rows(c, LEVEL1)
        A2, b2 = rows(c, LEVEL2)
        return step, float(np.sum((A1 @ step.qdot - b1) ** 2)), float(np.sum((A2 @ step.qdot - b2) ** 2))

    two, r1_two, r2_two = run(2)
    one, r1_one, r2_one = run(1)
    np.testing.assert_allclose(two.level_residuals, [r1_two, r2_two], rtol=1e-6, atol=1e-12)
    assert r1_two > 1.0  # level 1 cannot be met ...
    assert r1_two < r1_one - 1e-3  # ... but it is met better than when it shares a level ...
    assert r2_two > r2_one + 1e-3  # ... at the tilt's expense
    assert r1_two + r2_two >= r1_one + r2_one - 1e-9  # (one level minimises the sum)


def test_bad_priorities_and_criteria_raise():
    with pytest.raises(ValueError, match=r"unknown criterion 'joint_limit'; criteria are \[joint_limits"):
        settings(1, [{"criterion": "joint_limit"}])
    with pytest.raises(ValueError, match=r"weight must be positive"):
        settings(1, [{"criterion": "posture", "weight": 0.0}])
    with pytest.raises(ValueError, match=r"unknown key 'gian'"):
        settings(1, [{"criterion": "posture", "gian": 2.0}])
    with pytest.raises(ValueError, match=r"inequalities"):
        Controller(str(TASK), solver="pinv", settings=settings(2))
    c = Controller(str(TASK))  # the task file has no priorities: the single QP
    assert c.hierarchy is None
    with pytest.raises(ValueError, match=r"no priority levels"):
        c.set_priority("x", 1)
    c = controller(settings(2))
    with pytest.raises(ValueError, match=r"level 3 out of range \[1, 2\]"):
        c.set_priority("x", 3)
    with pytest.raises(ValueError, match=r"level 0 out of range"):
        c.set_priority("x", 0)
    with pytest.raises(ValueError, match=r"posture"):
        Controller(str(TASK), settings=settings(1, [{"criterion": "posture", "target": np.zeros(5)}]))
