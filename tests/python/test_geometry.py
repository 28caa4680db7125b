"""quatasc.geometry: Euler angles of all 12 sequences (intrinsic) and quaternions [w, x, y, z]."""
import numpy as np
import pytest

import quatasc
from quatasc.geometry import EulerSequence, euler_to_quaternion, quaternion_to_euler

SEQUENCES = ["XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ", "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]
RNG = np.random.default_rng(12)


def axis_rotation(axis, angle):
    c, s = np.cos(angle), np.sin(angle)
    i = "XYZ".index(axis)
    R = np.eye(3)
    j, k = (i + 1) % 3, (i + 2) % 3
    R[j, j], R[j, k], R[k, j], R[k, k] = c, -s, s, c
    return R


def rotation_matrix(Q):
    w, x, y, z = Q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def conventional_angles(sequence):
    """Random angles on the branch quaternion_to_euler returns, away from the singularity."""
    a, c = RNG.uniform(-np.pi + 0.01, np.pi - 0.01, 2)
    b = RNG.uniform(0.05, np.pi - 0.05) if sequence[0] == sequence[2] else RNG.uniform(-np.pi / 2 + 0.05, np.pi / 2 - 0.05)
    return np.array([a, b, c])


def test_the_twelve_sequences():
    assert list(quatasc.geometry.SEQUENCES) == SEQUENCES
    assert [s.name for s in EulerSequence.__members__.values()] == SEQUENCES


@pytest.mark.parametrize("sequence", SEQUENCES)
def test_intrinsic_convention(sequence):
    angles = conventional_angles(sequence)
    Q = euler_to_quaternion(sequence, angles)
    assert Q.shape == (4,) and Q[0] >= 0
    np.testing.assert_allclose(np.linalg.norm(Q), 1.0, atol=1e-15)
    # Intrinsic: R = R_a0(a) R_a1(b) R_a2(c), computed here without the library.
    R = axis_rotation(sequence[0], angles[0]) @ axis_rotation(sequence[1], angles[1]) @ axis_rotation(sequence[2], angles[2])
    np.testing.assert_allclose(rotation_matrix(Q), R, atol=1e-14)


@pytest.mark.parametrize("sequence", SEQUENCES)
def test_round_trips(sequence):
    for _ in range(50):
        angles = conventional_angles(sequence)
        np.testing.assert_allclose(quaternion_to_euler(sequence, euler_to_quaternion(sequence, angles)), angles,
                                   atol=1e-12)
        Q = RNG.normal(size=4)
        Q /= np.linalg.norm(Q)
        back = euler_to_quaternion(sequence, quaternion_to_euler(sequence, Q))
        np.testing.assert_allclose(back * np.sign(back @ Q), Q, atol=1e-12)  # q and -q are one rotation


@pytest.mark.parametrize("sequence", SEQUENCES)
def test_round_trip_at_the_singularity(sequence):
    middle = 0.0 if sequence[0] == sequence[2] else np.pi / 2
    Q = euler_to_quaternion(sequence, [0.7, middle, -0.2])
    angles = quaternion_to_euler(sequence, Q)
    assert angles[2] == pytest.approx(0.0, abs=1e-7)  # the convention: the outer rotation goes to the first angle
    back = euler_to_quaternion(sequence, angles)
    np.testing.assert_allclose(back * np.sign(back @ Q), Q, atol=1e-7)


def test_string_enum_and_case_are_the_same_sequence():
    angles = [-np.pi / 2, np.radians(36), np.pi / 2]
    Q = euler_to_quaternion("ZYZ", angles)
    np.testing.assert_array_equal(euler_to_quaternion(EulerSequence.ZYZ, angles), Q)
    np.testing.assert_array_equal(euler_to_quaternion("zyz", angles), Q)
    np.testing.assert_array_equal(quaternion_to_euler(EulerSequence.ZYZ, Q), quaternion_to_euler("ZYZ", Q))
    assert quatasc.geometry.is_proper("ZYZ") and not quatasc.geometry.is_proper(EulerSequence.XYZ)


def test_quaternion_is_normalised_first():
    Q = euler_to_quaternion("XYZ", [0.1, 0.2, 0.3])
    np.testing.assert_allclose(quaternion_to_euler("XYZ", 3.0 * Q), [0.1, 0.2, 0.3], atol=1e-14)


def test_bad_arguments_raise_value_error():
    with pytest.raises(ValueError, match=r"unknown Euler sequence 'ZZY'; sequences are \[XYX, .*ZYX\]"):
        euler_to_quaternion("ZZY", [0, 0, 0])
    with pytest.raises(ValueError, match=r"angles: expected shape \(3,\), got \(2,\)"):
        euler_to_quaternion("ZYZ", [0, 0])
    with pytest.raises(ValueError, match=r"quaternion: expected shape \(4,\), got \(3,\)"):
        quaternion_to_euler("ZYZ", [1, 0, 0])
    with pytest.raises(ValueError, match="finite non-zero quaternion"):
        quaternion_to_euler("ZYZ", [0, 0, 0, 0])
    with pytest.raises(ValueError, match="sequence: expected a string"):
        euler_to_quaternion(5, [0, 0, 0])
