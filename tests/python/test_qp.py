"""quatasc.qp: solve on the shared Maros-Meszaros files against their reference objectives,
the keyword-array form against the KKT conditions, statuses as `quatasc-qp solve` prints."""
import json
import re
import subprocess

import numpy as np
import pytest

import quatasc
from conftest import SHARED_DIR, SOURCE_DIR, program

# The set in $QUATASC_SHARED_DIR/data/maros_meszaros_pd when that is given (CI); otherwise
# the repository's copy of the same files, data/reference/maros_meszaros.
MM_DIR = SOURCE_DIR / "data" / "reference" / "maros_meszaros"
if SHARED_DIR is not None and (SHARED_DIR / "data" / "maros_meszaros_pd").is_dir():
    MM_DIR = SHARED_DIR / "data" / "maros_meszaros_pd"
MM_FILES = sorted(MM_DIR.glob("*.qp"))


def test_the_set_is_there():
    assert len(MM_FILES) == 18, MM_DIR


def test_backend_names_and_capabilities():
    names = quatasc.qp.backend_names()
    assert {"pinv", "active_set"} <= set(names)  # not pinned: a new backend is listed too
    for name in names:
        c = quatasc.qp.capabilities(name)
        assert 0 < c["accuracy"] < 1e-3 and c["hierarchy"]["proximal_weight"] >= 0
    assert not quatasc.qp.capabilities("pinv")["inequalities"]
    assert quatasc.qp.capabilities("active_set")["thread_safe"]
    with pytest.raises(ValueError, match=r"unknown solver 'qpoases'"):
        quatasc.qp.capabilities("qpoases")


def test_registry_names_from_python():
    assert quatasc.controller.output_mode_names()[:5] == ["free", "position", "velocity", "force", "torque"]
    assert {"identity", "paper"} <= set(quatasc.controller.weighting_names())
    assert "posture" in quatasc.controller.criterion_names()


@pytest.mark.parametrize("path", MM_FILES, ids=lambda p: p.stem)
def test_maros_meszaros_reference_objective(path):
    problem = quatasc.qp.read_qp_file(str(path))
    assert problem.name == path.stem
    result = quatasc.qp.solve(problem, solver="active_set")
    assert result.status == "solved"
    rel = abs(result.objective - problem.reference_objective) / max(1.0, abs(problem.reference_objective))
    assert rel <= 1e-6, (result.objective, problem.reference_objective)
    # The multipliers satisfy stationarity H x + g + A_eq^T y + C^T z_c + z_b = 0.
    r = problem.H @ result.x + problem.g + problem.A_eq.T @ result.y_eq + problem.C.T @ result.z_c + result.z_b
    assert np.abs(r).max() <= 1e-6 * (1 + np.abs(problem.H).max())
    # pinv has no inequalities: every one of these has some.
    assert quatasc.qp.solve(problem, solver="pinv").status == "unsupported"


@pytest.mark.parametrize("name,solver", [("HS21", "active_set"), ("HS35", "ipopt"), ("HS21", "pinv")])
def test_same_answer_as_the_quatasc_qp_program(name, solver):
    path = MM_DIR / f"{name}.qp"
    cli = json.loads(subprocess.run([program("quatasc-qp"), "solve", str(path), "--solver", solver],
                                    check=True, capture_output=True, text=True).stdout)
    result = quatasc.qp.solve(quatasc.qp.read_qp_file(str(path)), solver=solver)
    assert result.status == cli["status"]
    assert result.iterations == cli["iterations"]
    if cli["objective"] is None:
        assert result.objective is None
    else:
        assert result.objective == pytest.approx(cli["objective"], rel=1e-12)
        np.testing.assert_allclose(result.x, cli["x"], rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("solver", ["active_set", "ipopt"])
def test_keyword_form_bounds_and_equalities(solver):
    H = np.diag([10.0, 10.0, 1.0])
    g = np.array([-1.0, 0.5, 0.0])
    A_eq = np.array([[1.0, 1.0, 1.0]])
    b_eq = np.array([1.0])
    l, u = np.array([0.0, 0.0, 0.0]), np.array([1.0, 1.0, 0.5])
    r = quatasc.qp.solve(H, g, A_eq=A_eq, b_eq=b_eq, l=l, u=u, solver=solver)
    assert r.status == "solved"
    tol = quatasc.qp.capabilities(solver)["accuracy"]  # what the backend declares
    np.testing.assert_allclose(A_eq @ r.x, b_eq, atol=tol)
    np.testing.assert_allclose(H @ r.x + g + A_eq.T @ r.y_eq + r.z_b, 0, atol=tol * 10)
    assert r.x[2] == pytest.approx(0.5, abs=tol)  # the cheap variable sits on its upper bound
    assert r.z_b[2] > 0 and r.objective == pytest.approx(0.5 * r.x @ H @ r.x + g @ r.x, rel=1e-12)
    assert set(r.multipliers) == {"y_eq", "z_c", "z_b"}


def test_inequality_rows_and_infeasible_status():
    H, g = np.eye(2), np.array([-2.0, -2.0])
    C = np.array([[1.0, 1.0]])
    r = quatasc.qp.solve(H, g, C=C, u_c=[1.0])  # l_c defaults to -inf
    assert r.status == "solved"
    np.testing.assert_allclose(r.x, [0.5, 0.5], atol=1e-12)
    assert r.z_c[0] > 0  # at the upper side
    bad = quatasc.qp.solve(H, g, C=C, l_c=[2.0], u_c=[3.0], l=[0, 0], u=[0.5, 0.5])
    assert bad.status == "infeasible" and bad.objective is None and np.all(np.isfinite(bad.x))


def test_solver_settings_change_the_backend_and_are_validated():
    # min ½|x − 2·1|² with x ≤ 0: the cold active-set method adds the four bounds one by one.
    H, g, u = np.eye(4), np.full(4, -2.0), np.zeros(4)
    assert quatasc.qp.solve(H, g, u=u).status == "solved"
    limited = quatasc.qp.solve(H, g, u=u, settings={"max_iterations": 1})
    assert limited.status == "iteration_limit" and limited.iterations == 1 and np.all(np.isfinite(limited.x))
    clamped = quatasc.qp.solve(np.eye(2), np.zeros(2), A_eq=[[1.0, 1.0]], b_eq=[4.0], u=[1.5, 1.5],
                               solver="pinv", settings={"clamp": True})
    assert clamped.status == "solved"
    np.testing.assert_allclose(clamped.x, [1.5, 1.5])
    with pytest.raises(ValueError, match=r"solver 'active_set': setting max_iterations = -1 is out of range"):
        quatasc.qp.solve(H, g, u=u, settings={"max_iterations": -1})
    with pytest.raises(ValueError, match=r"unknown setting 'max_iter'; valid settings are \[max_iterations, "):
        quatasc.qp.solve(H, g, u=u, settings={"max_iter": 5})
    with pytest.raises(ValueError, match=r"settings: 'max_iterations' must be a number or a bool"):
        quatasc.qp.solve(H, g, u=u, settings={"max_iterations": "5"})


def test_problem_object_and_keyword_form_agree():
    p = quatasc.qp.read_qp_file(str(MM_DIR / "HS76.qp"))
    a = quatasc.qp.solve(p)
    b = quatasc.qp.solve(p.H, p.g, A_eq=p.A_eq, b_eq=p.b_eq, C=p.C, l_c=p.l_c, u_c=p.u_c, l=p.l, u=p.u)
    np.testing.assert_allclose(a.x, b.x, atol=1e-12)
    assert b.objective == pytest.approx(a.objective - p.r, abs=1e-12)  # arrays alone carry no constant r
    q = quatasc.qp.Problem(p.H, p.g, A_eq=p.A_eq, b_eq=p.b_eq, C=p.C, l_c=p.l_c, u_c=p.u_c, l=p.l, u=p.u)
    assert q.dimensions == p.dimensions and np.isnan(q.reference_objective)
    np.testing.assert_allclose(quatasc.qp.solve(q).x, a.x, atol=1e-12)


def test_shapes_and_names_raise_value_error():
    H, g = np.eye(3), np.zeros(3)
    cases = [
        (dict(H=np.ones((3, 2)), g=g), r"H: expected shape \(n, n\), got \(3, 2\)"),
        (dict(H=H, g=np.zeros(2)), r"g: expected shape \(3,\), got \(2,\)"),
        (dict(H=H, g=g, A_eq=np.ones((2, 2)), b_eq=np.ones(2)), r"A_eq: expected shape \(n, 3\), got \(2, 2\)"),
        (dict(H=H, g=g, A_eq=np.ones((2, 3)), b_eq=np.ones(3)), r"b_eq: expected shape \(2,\), got \(3,\)"),
        (dict(H=H, g=g, A_eq=np.ones((2, 3))), r"b_eq: required with A_eq"),
        (dict(H=H, g=g, C=np.ones((1, 3)), l_c=np.ones(2)), r"l_c: expected shape \(1,\), got \(2,\)"),
        (dict(H=H, g=g, l_c=np.ones(1)), r"C: required with l_c"),
        (dict(H=H, g=g, u=np.ones((3, 1))), r"u: expected shape \(3,\), got \(3, 1\)"),
        (dict(H=H, g=g, l="abc"), r"l: expected a float64 array, got str"),
        (dict(H=H, g=g, solver="cplex"), r"unknown solver 'cplex'; valid solvers are \["
         + re.escape(", ".join(quatasc.qp.backend_names())) + r"\]"),
    ]
    for kwargs, message in cases:
        with pytest.raises(ValueError, match=message):
            quatasc.qp.solve(**kwargs)
    p = quatasc.qp.Problem(H, g)
    with pytest.raises(ValueError, match=r"H: expected shape \(3, 3\), got \(2, 2\)"):
        p.H = np.eye(2)
    with pytest.raises(ValueError, match="either a Problem or the arrays"):
        quatasc.qp.solve(p, g)


def test_bad_qp_files_name_file_line_and_field(tmp_path):
    path = tmp_path / "BROKEN.qp"
    text = (MM_DIR / "HS21.qp").read_text().splitlines()
    i = next(k for k, line in enumerate(text) if line.startswith("P "))
    text[i + 1] = "0 x 1.0"
    path.write_text("\n".join(text) + "\n")
    with pytest.raises(ValueError, match=rf"^{re.escape(str(path))}:{i + 2}: P entry column: expected an integer, got 'x'$"):
        quatasc.qp.read_qp_file(str(path))
    with pytest.raises(ValueError, match="cannot open"):
        quatasc.qp.read_qp_file(str(tmp_path / "missing.qp"))
    # A hierarchy (priority section) is not read as one QP: that would drop its priorities.
    hierarchy = SOURCE_DIR / "data" / "reference" / "hierarchy" / "HGEN1.qp"
    with pytest.raises(ValueError, match=r"HGEN1\.qp:0: priority: a hierarchy"):
        quatasc.qp.read_qp_file(str(hierarchy))
