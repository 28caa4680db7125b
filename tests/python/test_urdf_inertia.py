"""quatasc.robot.load_urdf on URDFs as users have them: an inertia that breaks the triangle
inequality (tests/robot/data/panda_link6_inertia.urdf, the published Panda link 6) loads with
a UserWarning naming file, line and link; strict=True refuses it with the C++ message; a
physical robot loads strictly without a warning; a negative mass is refused either way."""
import warnings

import pytest

import quatasc
from conftest import IRB140, SOURCE_DIR

PANDA_LINK6 = SOURCE_DIR / "tests" / "robot" / "data" / "panda_link6_inertia.urdf"
TRIANGLE = ("link 'panda_link6': <inertial>: <inertia>: principal moments (0.00134, 0.0043, 0.00596) kg m^2 "
            "break the triangle inequality (0.00134 + 0.0043 < 0.00596), so they are not the inertia of a rigid body")


def test_lenient_load_warns_naming_file_line_and_link():
    with pytest.warns(UserWarning) as caught:
        model = quatasc.robot.load_urdf(str(PANDA_LINK6), "panda_link0", "panda_link8")
    assert [str(w.message) for w in caught] == [f"{PANDA_LINK6}:15: {TRIANGLE}; loaded as written"]
    assert model.dof == 2


def test_strict_load_refuses_it():
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no warning either
        with pytest.raises(ValueError) as error:
            quatasc.robot.load_urdf(str(PANDA_LINK6), "panda_link0", "panda_link8", strict=True)
    assert str(error.value) == f"{PANDA_LINK6}:15: {TRIANGLE} (refused by the strict load)"


def test_string_load_warns_too_and_a_filter_set_to_error_raises():
    text = PANDA_LINK6.read_text()
    with pytest.warns(UserWarning, match=r"^<string>:15: link 'panda_link6'"):
        quatasc.robot.load_urdf_string(text, "panda_link0", "panda_link8")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(UserWarning):
            quatasc.robot.load_urdf_string(text, "panda_link0", "panda_link8")


def test_a_physical_robot_loads_strictly_without_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        model = quatasc.robot.load_urdf(str(IRB140), "base_link", "tool0", strict=True)
    assert model.dof == 6


def test_a_negative_mass_is_refused_even_when_lenient():
    text = PANDA_LINK6.read_text()
    assert '<mass value="1.67"/>' in text
    broken = text.replace('<mass value="1.67"/>', '<mass value="-1.67"/>', 1)
    for strict in (False, True):
        with pytest.raises(ValueError, match="panda_link6"):
            quatasc.robot.load_urdf_string(broken, "panda_link0", "panda_link8", strict=strict)
