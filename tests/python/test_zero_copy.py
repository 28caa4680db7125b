"""No needless copies, and no aliasing where a copy is documented (`docs/python_guide.md#python-copies`):
a Problem's fields are views of the C++ problem that solve() uses as it is; inputs copied
into stored state do not follow later changes of the caller's arrays."""
import numpy as np

import quatasc
from conftest import TASK


def small_problem():
    H = np.diag([2.0, 4.0])
    g = np.array([-2.0, -4.0])
    return H, g


def test_problem_fields_are_views_solve_uses_in_place():
    H, g = small_problem()
    p = quatasc.qp.Problem(H, g, l=[-10, -10], u=[10, 10])
    assert np.shares_memory(p.g, p.g) and p.g.base is not None  # the same C++ memory each time
    assert not np.shares_memory(p.g, g)  # the constructor copied
    np.testing.assert_allclose(quatasc.qp.solve(p).x, [1.0, 1.0])
    view = p.g
    view[:] = [-4.0, -8.0]  # writes into the stored problem
    np.testing.assert_allclose(p.g, [-4.0, -8.0])
    np.testing.assert_allclose(quatasc.qp.solve(p).x, [2.0, 2.0])
    p.H[0, 0] = 4.0  # a matrix field too (column-major view)
    np.testing.assert_allclose(quatasc.qp.solve(p).x, [1.0, 2.0])
    assert p.H.flags["F_CONTIGUOUS"]


def test_inputs_changed_after_the_call_do_not_change_stored_state():
    H, g = small_problem()
    p = quatasc.qp.Problem(H, g)
    g[:] = 100.0
    H[:] = 0.0
    np.testing.assert_allclose(p.g, [-2.0, -4.0])
    np.testing.assert_allclose(np.diag(p.H), [2.0, 4.0])
    new_g = np.array([-6.0, -8.0])
    p.g = new_g  # assignment copies
    new_g[:] = 0.0
    np.testing.assert_allclose(p.g, [-6.0, -8.0])
    H, g = small_problem()
    r = quatasc.qp.solve(H, g)
    g[:] = 0.0
    np.testing.assert_allclose(r.x, [1.0, 1.0])


def test_result_arrays_are_views_of_their_result():
    H, g = small_problem()
    a = quatasc.qp.solve(H, g)
    b = quatasc.qp.solve(H, 2 * g)
    assert np.shares_memory(a.x, a.x) and not np.shares_memory(a.x, b.x)
    np.testing.assert_allclose(a.x, [1.0, 1.0])


def test_controller_steps_are_copies_and_q_is_not_kept():
    c = quatasc.controller.Controller(str(TASK))
    q = c.initial_q.copy()
    c.measure(q, np.zeros(6))
    for name in c.output_names:
        c.set_mode(name, "position")
    c.hold_current()
    c.set_position_reference("x", c.y[0] + 0.01)
    first = c.update(q, np.zeros(6))
    qdot = first.qdot.copy()
    assert np.shares_memory(first.qdot, first.qdot)  # a view of the step, not a new array per access
    q[:] = np.nan  # the caller's array after the call
    np.testing.assert_array_equal(first.qdot, qdot)
    second = c.update(c.initial_q + 0.01, np.zeros(6))  # the next sample does not overwrite the first step
    assert not np.shares_memory(first.qdot, second.qdot)
    np.testing.assert_array_equal(first.qdot, qdot)
    assert not np.array_equal(second.qdot, qdot)


def test_model_attributes_are_copies(irb140):
    lower = irb140.lower_limits
    lower[:] = 0.0
    assert irb140.lower_limits[0] < 0.0
