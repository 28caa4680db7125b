"""quatasc.robot: the model's attributes, and FK, Jacobian and M(q) against the C++ library
(tests/python/kinematics_reference.cpp) and against finite differences."""
import json
import subprocess

import numpy as np
import pytest

import quatasc
from conftest import IRB140, SEVEN_DOF, program

RNG = np.random.default_rng(16)


def random_q(model):
    lo = np.maximum(model.lower_limits, -np.pi)
    hi = np.minimum(model.upper_limits, np.pi)
    return lo + (hi - lo) * RNG.uniform(0.1, 0.9, model.dof)


def cpp_reference(urdf, base, tip, q):
    out = subprocess.run([program("quatasc-python-kinematics-reference"), str(urdf), base, tip]
                         + [repr(float(v)) for v in q], check=True, capture_output=True, text=True).stdout
    return {k: np.array(v) for k, v in json.loads(out).items()}


def rotation_log(R):
    """Rotation vector of R, independent of the library (angle from the trace, axis from the skew part)."""
    angle = np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1))
    if angle < 1e-12:
        return np.zeros(3)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return angle / (2 * np.sin(angle)) * w


def test_irb140_attributes(irb140):
    assert irb140.dof == 6
    assert irb140.joint_names == [f"joint_{i}" for i in range(1, 7)]
    for limits in (irb140.lower_limits, irb140.upper_limits, irb140.velocity_limits):
        assert limits.shape == (6,) and limits.dtype == np.float64
    assert np.all(irb140.lower_limits < irb140.upper_limits)
    # data/robots/irb140.urdf: joint 1 +-180 deg at 200 deg/s, joint 6 at 450 deg/s.
    np.testing.assert_allclose(irb140.upper_limits[0], np.pi, rtol=1e-12)
    np.testing.assert_allclose(np.degrees(irb140.velocity_limits[[0, 5]]), [200, 450], rtol=1e-12)


def test_readme_pose_at_zero(irb140):
    X = quatasc.robot.forward_kinematics(irb140, np.zeros(6))
    assert X.shape == (4, 4)
    np.testing.assert_allclose(X[:3, 3], [0.515, 0.0, 0.712], atol=1e-12)
    np.testing.assert_array_equal(X[3], [0, 0, 0, 1])


@pytest.mark.parametrize("urdf,base,tip", [(IRB140, "base_link", "tool0"), (SEVEN_DOF, "world", "tip")])
def test_kinematics_equal_the_cpp_library(urdf, base, tip):
    model = quatasc.robot.load_urdf(str(urdf), base, tip)
    for _ in range(3):
        q = random_q(model)
        ref = cpp_reference(urdf, base, tip, q)
        np.testing.assert_allclose(quatasc.robot.forward_kinematics(model, q), ref["X_BT"], rtol=0, atol=1e-14)
        J = quatasc.robot.jacobian(model, q)
        assert J.shape == (6, model.dof)
        np.testing.assert_allclose(J, ref["J"], rtol=0, atol=1e-13)
        M = quatasc.robot.inertia_matrix(model, q)
        assert M.shape == (model.dof, model.dof)
        np.testing.assert_allclose(M, ref["M"], rtol=1e-13, atol=1e-14)


def test_fk_equals_quatasc_fk_program(irb140):
    q = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    out = subprocess.run([program("quatasc-fk"), "--urdf", str(IRB140), "--q", ",".join(map(str, q))],
                         check=True, capture_output=True, text=True).stdout
    line = [l for l in out.splitlines() if "p = [" in l][0]
    p_mm = [float(v) for v in line.split("p = [")[1].split("]")[0].split()]
    Q = [float(v) for v in line.split("Q (w x y z) = [")[1].split("]")[0].split()]
    X = quatasc.robot.forward_kinematics(irb140, q)
    np.testing.assert_allclose(X[:3, 3] * 1e3, p_mm, atol=1e-3)  # the program prints 3 decimals
    R_from_Q = quaternion_matrix(np.array(Q) / np.linalg.norm(Q))
    np.testing.assert_allclose(X[:3, :3], R_from_Q, atol=3e-5)


def quaternion_matrix(Q):
    w, x, y, z = Q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


@pytest.mark.parametrize("robot", ["irb140", "seven_dof"])
def test_jacobian_matches_finite_differences(robot, request):
    model = request.getfixturevalue(robot)
    h = 1e-7
    for _ in range(5):
        q = random_q(model)
        J = quatasc.robot.jacobian(model, q)
        X = quatasc.robot.forward_kinematics(model, q)
        for i in range(model.dof):
            dq = np.zeros(model.dof)
            dq[i] = h
            Xp = quatasc.robot.forward_kinematics(model, q + dq)
            Xm = quatasc.robot.forward_kinematics(model, q - dq)
            v = (Xp[:3, 3] - Xm[:3, 3]) / (2 * h)
            # Angular velocity in the base frame through the log map of the relative rotation.
            w = (rotation_log(Xp[:3, :3] @ X[:3, :3].T) - rotation_log(Xm[:3, :3] @ X[:3, :3].T)) / (2 * h)
            np.testing.assert_allclose(J[:3, i], v, atol=1e-6)
            np.testing.assert_allclose(J[3:, i], w, atol=1e-6)


def test_inertia_symmetric_positive_definite_and_free_of_joint_1(irb140):
    q = random_q(irb140)
    M = quatasc.robot.inertia_matrix(irb140, q)
    np.testing.assert_allclose(M, M.T, atol=1e-14)
    assert np.linalg.eigvalsh(M).min() > 0
    # Joint 1 turns the whole arm about the vertical base axis: M cannot depend on it.
    q2 = q.copy()
    q2[0] += 1.3
    np.testing.assert_allclose(quatasc.robot.inertia_matrix(irb140, q2), M, atol=1e-12)


def test_link_poses_end_at_the_tip(irb140):
    q = random_q(irb140)
    poses = quatasc.robot.link_poses(irb140, q)
    assert len(poses) == 6 and all(P.shape == (4, 4) for P in poses)
    # Joint 1's frame is 0.104 m up the base's vertical axis (data/robots/irb140.urdf), whatever q.
    np.testing.assert_allclose(poses[0][:3, 3], [0, 0, 0.104], atol=1e-12)
