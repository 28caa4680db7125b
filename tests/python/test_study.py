"""quatasc.study: Sweep, RunPolicy, run and write_report (the C++ study layer). The sweep runs
in threads of the interpreter's process (no fork), its results are typed, and to_dict() is
the compare.json that write_report writes."""
import json
import os

import pytest

import quatasc
import quatasc.study as study


def test_validate_names_the_field_and_the_valid_choices():
    s = study.Sweep.standard()
    s.validate()
    assert s.task_file == quatasc.assembly.default_task_file()
    s.solvers = ["simplex"]
    with pytest.raises(ValueError, match=r"^solvers: unknown value 'simplex'; valid values are \[pinv, active_set"):
        s.validate()
    s = study.Sweep.standard()
    s.seeds = 0
    with pytest.raises(ValueError, match=r"^seeds: expected 1..100000, got 0$"):
        s.validate()
    # quatasc.assembly.compare names its own keyword for the resolution axis.
    with pytest.raises(ValueError, match=r"^weightings: unknown value 'heavy'; valid values are \["):
        quatasc.assembly.compare(weightings=["heavy"], seeds=1)


def test_a_two_seed_sweep_runs_in_this_process_and_writes_its_report(tmp_path):
    s = study.Sweep.standard()
    s.solvers = ["active_set"]
    s.resolutions = ["paper"]
    s.representations = ["quaternion"]
    s.seeds = 2
    s.first_seed = 1001
    policy = study.RunPolicy()
    policy.jobs = 2
    pid = os.getpid()
    r = study.run(s, policy)
    assert os.getpid() == pid
    assert [(run.resolution, run.seed) for run in r.runs] == [("paper", 1001), ("paper", 1002)]
    assert all(run.success for run in r.runs), [run.reason for run in r.runs]
    cell = r.cells[0]
    assert (cell.solver, cell.resolution, cell.representation, cell.runs, cell.successes) == \
        ("active_set", "paper", "quaternion", 2, 2)
    assert cell.success_rate == 1.0
    times = sorted(run.metric("cycle_time_s") for run in r.runs)
    assert cell.metric("cycle_time_s") == pytest.approx(sum(times) / 2)  # the median of two
    assert 10.0 < times[0] < 40.0
    assert [p.metric for p in r.paired] == []  # one cell: nothing to pair
    study.write_report(r, str(tmp_path))
    written = json.loads((tmp_path / "compare.json").read_text())
    d = r.to_dict()
    assert written["cells"] == d["cells"] and written["runs"] == d["runs"] and written["paired"] == d["paired"]
    assert written["runs"][1]["seed"] == 1002
    assert (tmp_path / "compare.csv").exists() and (tmp_path / "compare.md").exists()
