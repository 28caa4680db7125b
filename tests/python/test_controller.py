"""quatasc.controller: Controller from the task file and from ChainBuilder / TaskBuilder;
update never raises; A against finite differences of the outputs; a closed loop converges."""
import re

import numpy as np
import pytest

import quatasc
from conftest import TASK
from quatasc.controller import ChainBuilder, Controller, TaskBuilder


def T(x=0.0, y=0.0, z=0.0, R=np.eye(3)):
    X = np.eye(4)
    X[:3, :3], X[:3, 3] = R, [x, y, z]
    return X


def Rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def Ry(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


Q_README = np.array([0.039, 0.557, 0.505, -1.580, -0.554, -1.244])


def readme_task(irb140):
    """The README's e-stop chain of section 4.1 (tests/task/readme_example.cpp), built in Python."""
    chain = (ChainBuilder().world_to_o1(T(0.42, 0.08, 0.05)).fixed("case_to_hole", T(0.04, 0.03, 0.05))
             .frame_f1().translation("x", "x").translation("y", "y").translation("z", [0, 0, 1])
             .euler("Q", "ZYZ", [-np.pi / 2, np.radians(36), np.pi / 2]).frame_f2()
             .fixed("tip_to_gripper", T(0.02, 0.04, 0.13, Rx(np.pi) @ Ry(0.4))).build())
    assert chain.scalar_names == ["x", "y", "z"]
    return (TaskBuilder(chain, irb140.dof).grasp(T(0, 0, 0.025)).feature_output("x", "x").feature_output("y", "y")
            .feature_output("z", "z").angular_velocity_output("wx", "Q", "x").angular_velocity_output("wy", "Q", "y")
            .build())


@pytest.fixture
def task_controller():
    c = Controller(str(TASK))
    assert c.measure(c.initial_q, np.zeros(6))
    for name in c.output_names:
        c.set_mode(name, "position")
        c.set_gains(name, 2.0, 0.0)
    c.hold_current()
    return c


def test_from_the_task_file(task_controller):
    c = task_controller
    assert c.output_names == ["x", "y", "z", "wx", "wy", "wz"]
    assert c.dof == 6 and c.solver == "active_set" and c.initial_q.shape == (6,)
    step = c.update(c.initial_q, np.zeros(6))
    assert step.qp_status == "solved" and not step.fallback and step.active_rows == 6
    np.testing.assert_allclose(step.qdot, 0.0, atol=1e-12)  # holding where it is
    c.set_position_reference("x", c.y[0] + 0.01)
    step = c.update(c.initial_q, np.zeros(6))
    assert step.qp_status == "solved" and np.abs(step.qdot).max() > 1e-3
    np.testing.assert_allclose(c.A @ step.qdot, c.ydot_d, atol=1e-10)  # the rows hold (no bound active)
    assert c.ydot_d[0] == pytest.approx(2.0 * 0.01, rel=1e-6)  # K_p (y_d - y)


def test_overrides_from_python():
    c = Controller(str(TASK), solver="pinv", weighting="inertia", representation="zyz")
    assert c.solver == "pinv"
    valid = re.escape(", ".join(quatasc.qp.backend_names()))
    with pytest.raises(ValueError, match=r"unknown solver 'qpoases'; valid solvers are \[" + valid + r"\]"):
        Controller(str(TASK), solver="qpoases")
    with pytest.raises(ValueError, match="weighting"):
        Controller(str(TASK), weighting="heavy")


def test_update_never_raises(task_controller):
    c = task_controller
    for q, w in [(c.initial_q[:5], np.zeros(6)), (c.initial_q, np.zeros(5)), ("q", None), (None, [1, 2]),
                 (np.full(6, np.nan), np.zeros(6)), (c.initial_q, np.array([0, 0, np.inf, 0, 0, 0])),
                 (c.initial_q.reshape(2, 3), np.zeros(6))]:
        step = c.update(q, w)
        assert step.fallback and step.qp_status != "solved"
        np.testing.assert_array_equal(step.qdot, 0.0)
    # and recovers on the next good reading
    step = c.update(c.initial_q, np.zeros(6))
    assert step.qp_status == "solved" and not step.fallback
    # integer lists are converted
    assert not c.update(list(c.initial_q), [0, 0, 0, 0, 0, 0]).fallback


def test_closed_loop_reaches_a_reference(task_controller):
    c = task_controller
    q = c.initial_q.copy()
    c.update(q, np.zeros(6))
    target = c.y[:3] + np.array([0.005, -0.004, 0.003])
    for i, name in enumerate(["x", "y", "z"]):
        c.set_position_reference(name, target[i])
    h = 0.004
    for _ in range(1000):  # 4 s at K_p = 2/s: the error falls by e^-8
        q += h * c.update(q, np.zeros(6)).qdot
    c.measure(q, np.zeros(6))
    np.testing.assert_allclose(c.y[:3], target, atol=2e-5)


def test_from_builders_rows_match_finite_differences(irb140):
    c = Controller(irb140, readme_task(irb140), weighting="paper")
    np.testing.assert_allclose(np.diag(c.weighting_matrix), [10, 10, 10, 1, 1, 1])
    assert c.measure(Q_README, np.zeros(6))
    np.testing.assert_allclose(c.y[:3], [0, 0, 0.03], atol=2e-3)  # as the C++ README example checks
    A = c.A
    assert A.shape == (5, 6)
    rng = np.random.default_rng(3)
    h = 1e-7
    for _ in range(3):
        qdot = rng.normal(size=6)
        c.measure(Q_README + h * qdot, np.zeros(6))
        y_plus = c.y
        c.measure(Q_README - h * qdot, np.zeros(6))
        y_minus = c.y
        np.testing.assert_allclose(A[:3] @ qdot, (y_plus[:3] - y_minus[:3]) / (2 * h), atol=1e-6)


def test_force_mode_from_builders(irb140):
    c = Controller(irb140, readme_task(irb140), weighting="paper", solver="active_set")
    c.measure(Q_README, np.zeros(6))
    for i in range(3):
        c.set_mode(i, "force")
        c.set_gains(i, 0.0, 0.002)
    c.set_force_reference("z", 10.0)
    c.set_mode("wx", "position")
    c.set_mode("wy", "position")
    c.hold_current()
    step = c.update(Q_README, np.array([0, 0, -4.0, 0, 0, 0]))
    assert step.qp_status == "solved"
    assert c.generalized_force[2] > 2.0 and c.ydot_d[2] < 0.0  # as tests/task/readme_example.cpp


def test_builder_and_mode_errors(irb140):
    with pytest.raises(ValueError, match="zero length"):
        ChainBuilder().frame_f1().rotation("r", [0, 0, 0])
    with pytest.raises(ValueError, match=r"axis: expected 'x', 'y', 'z' or a 3-vector, got 'w'"):
        ChainBuilder().translation("t", "w")
    with pytest.raises(ValueError, match="X: expected a 4x4 rigid transform"):
        ChainBuilder().fixed("f", 2 * np.eye(4))
    c = Controller(irb140, readme_task(irb140))
    with pytest.raises(ValueError, match="unknown output 'zz'"):
        c.set_mode("zz", "position")
    with pytest.raises(ValueError, match=r"mode: unknown output mode 'hover'"):
        c.set_mode("x", "hover")
    with pytest.raises(ValueError, match=r"force"):
        c.set_mode("wx", "force")  # an angular-velocity output takes torque, not force
    with pytest.raises(ValueError, match=r"weighting: expected shape \(6,\), got \(5,\)"):
        Controller(irb140, readme_task(irb140), weighting=np.ones(5))


def test_pose_task_on_the_seven_joint_robot(seven_dof):
    """Another robot (prismatic and continuous joints, one redundant DOF): o1 = world, chi_f = tip position
    and orientation; the tip moves 1 cm along each axis and keeps its orientation."""
    chain = (ChainBuilder().frame_f1().translation("x", "x").translation("y", "y").translation("z", "z")
             .quaternion("Q").frame_f2().build())
    builder = TaskBuilder(chain, seven_dof.dof)
    for a in "xyz":
        builder.feature_output(a, a).angular_velocity_output("w" + a, "Q", a)
    c = Controller(seven_dof, builder.build(), weighting="identity")
    q = (np.clip(seven_dof.lower_limits, -1, 1) + np.clip(seven_dof.upper_limits, -1, 1)) / 2 + 0.1
    X0 = quatasc.robot.forward_kinematics(seven_dof, q)
    assert c.measure(q, np.zeros(6))
    np.testing.assert_allclose(c.y[[0, 2, 4]], X0[:3, 3], atol=1e-9)  # outputs x, wx, y, wy, z, wz
    for name in c.output_names:
        c.set_mode(name, "position")
        c.set_gains(name, 2.0, 0.0)
    c.hold_current()
    target = X0[:3, 3] + [0.01, -0.01, 0.01]
    for i, a in enumerate("xyz"):
        c.set_position_reference(a, target[i])
    for _ in range(1500):
        step = c.update(q, np.zeros(6))
        assert step.qp_status == "solved"
        q = q + 0.004 * step.qdot
    X = quatasc.robot.forward_kinematics(seven_dof, q)
    np.testing.assert_allclose(X[:3, 3], target, atol=1e-6)
    np.testing.assert_allclose(X[:3, :3], X0[:3, :3], atol=1e-8)
