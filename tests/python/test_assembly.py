"""quatasc.assembly: a run inserts and its summary equals summary.json of the same
`quatasc-bench run` (timings aside), its log holds log.csv's columns; compare returns
compare.json's cells, runs and paired tables; both release the GIL."""
import csv
import json
import re
import subprocess
import threading
import time

import numpy as np
import pytest

import quatasc
from conftest import SOURCE_DIR, program

TIMING_FIELDS = {"step_time_us", "solve_time_us"}  # wall-clock: differ between any two runs
TIMING_COLUMNS = {"step_time_us", "solve_time_us"}
OPTIONS = dict(solver="active_set", weighting="identity", seed=1, draw_uncertainty=True)


@pytest.fixture(scope="module")
def python_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("python_run")
    return quatasc.assembly.run(**OPTIONS, out_dir=str(out), write_plots=False), out


@pytest.fixture(scope="module")
def program_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("program_run")
    subprocess.run([program("quatasc-bench"), "run", "--solver", "active_set", "--weighting", "identity", "--seed", "1",
                    "--draw-uncertainty", "--out", str(out), "--quiet"], check=True, capture_output=True)
    return out


def without_timings(summary):
    return {k: v for k, v in summary.items() if k not in TIMING_FIELDS}


def test_run_inserts(python_run):
    result, _ = python_run
    s = result.summary
    assert s["success"] and s["reason"] == "reached 'done'"
    assert s["insertion_depth_mm"] == pytest.approx(s["full_depth_mm"], abs=0.1)
    assert s["solver"] == "active_set" and s["weighting"] == "identity" and s["seed"] == 1


def test_summary_equals_summary_json_of_the_program(python_run, program_run):
    result, _ = python_run
    program_summary = json.loads((program_run / "summary.json").read_text())
    assert set(result.summary) == set(program_summary)
    assert without_timings(result.summary) == without_timings(program_summary)


def test_summary_equals_its_own_summary_json(python_run):
    result, out = python_run
    assert result.summary == json.loads((out / "summary.json").read_text())  # timings included


def test_log_has_the_columns_of_log_csv(python_run, program_run):
    result, _ = python_run
    with open(program_run / "log.csv") as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    assert list(result.log) == header
    n = len(rows)
    assert all(len(column) == n for column in result.log.values())
    assert result.summary["samples"] == n
    for c, name in enumerate(header):
        values = [r[c] for r in rows]
        if name == "state":
            assert list(result.log[name]) == values
        elif name not in TIMING_COLUMNS:
            column = result.log[name]
            assert column.dtype == np.float64 and column.shape == (n,)
            np.testing.assert_allclose(column, np.array(values, dtype=float), rtol=1e-8, atol=1e-12, err_msg=name)


def test_compare_returns_cells_runs_and_paired(python_run, tmp_path):
    result, _ = python_run
    sweep = quatasc.assembly.compare(solvers=["active_set"], weightings=["identity", "paper"],
                                     representations=["quaternion"], seeds=1, first_seed=1, jobs=2,
                                     out_dir=str(tmp_path))
    assert [(c["weighting"], c["runs"]) for c in sweep.cells] == [("identity", 1), ("paper", 1)]
    assert [(r["weighting"], r["seed"]) for r in sweep.runs] == [("identity", 1), ("paper", 1)]
    # The identity run of the sweep is the same draw as python_run: the same run.
    row = sweep.runs[0]
    s = result.summary
    assert row["success"] == s["success"] and row["reason"] == s["reason"]
    for key in ("cycle_time_s", "peak_force_N", "motion_wrist_rad", "kinetic_energy_J", "insertion_depth_mm"):
        assert row[key] == pytest.approx(s[key], rel=1e-8), key
    assert {p["factor"] for p in sweep.paired} == {"weighting"}
    assert any(p["metric"] == "success_rate" and p["a"] == "identity" and p["b"] == "paper" for p in sweep.paired)
    # and it is compare.json of the program's report, written to out_dir
    written = json.loads((tmp_path / "compare.json").read_text())
    assert written["cells"] == sweep.cells and written["runs"] == sweep.runs and written["paired"] == sweep.paired
    assert (tmp_path / "compare.csv").exists() and (tmp_path / "compare.md").exists()


def test_case_offset_and_tilt_are_given_as_the_cli_takes_them():
    r = quatasc.assembly.run(case_offset=[1.5, -0.5, 0.8], case_tilt=[0.3, -0.2], max_time=0.1)
    truth = r.summary["truth"]
    assert (truth["case_dx_mm"], truth["case_dy_mm"], truth["case_dyaw_deg"]) == pytest.approx((1.5, -0.5, 0.8))
    assert (truth["case_roll_deg"], truth["case_pitch_deg"]) == pytest.approx((0.3, -0.2))
    assert r.summary["stopped_at_max_time"] and len(r.log["t"]) == 25


def test_injected_fault_stops_the_run_as_in_the_program():
    r = quatasc.assembly.run(inject_faults=["nan@1.0"], max_time=3.0)
    s = r.summary
    assert not s["success"] and s["fault_sample"] == 250 and s["fault_time_s"] == pytest.approx(1.0)
    assert s["reason"].startswith("sensor fault: ") and s["injected_sensor_samples"] >= 1
    with pytest.raises(ValueError, match="bogus"):
        quatasc.assembly.run(inject_faults=["bogus@1"])


def test_configuration_errors_raise_value_error():
    bad = SOURCE_DIR / "tests" / "assembly" / "bad_tasks" / "unknown_output.yaml"
    with pytest.raises(ValueError, match=rf"^{re.escape(str(bad))}:21: state 'approach': unknown output 'zz'; "
                                         r"outputs are \[z, wx\]$"):
        quatasc.assembly.run(task=str(bad))
    with pytest.raises(ValueError, match=r"unknown solver 'fast'"):
        quatasc.assembly.run(solver="fast")
    with pytest.raises(ValueError, match=r"case_offset: expected shape \(3,\), got \(2,\)"):
        quatasc.assembly.run(case_offset=[1, 2])
    with pytest.raises(ValueError, match=r"case_tilt: each angle must lie within \+-10 deg"):
        quatasc.assembly.run(case_tilt=[12, 0])
    with pytest.raises(ValueError, match=r"valid"):
        quatasc.assembly.compare(weightings=["heavy"], seeds=1)
    with pytest.raises(ValueError, match=r"shard: expected 0 <= I < N, got '2/2'"):
        quatasc.assembly.compare(shard="2/2")


def test_run_releases_the_gil():
    span = {}

    def worker():
        span["begin"] = time.perf_counter()
        quatasc.assembly.run(max_time=6.0, write_plots=False)  # into contact: a few hundred ms
        span["end"] = time.perf_counter()

    thread = threading.Thread(target=worker)
    ticks = []
    thread.start()
    while thread.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.001)  # gives the GIL away; getting it back needs the worker not to hold it
    thread.join()
    assert span["end"] - span["begin"] > 0.05
    inside = [t for t in ticks if span["begin"] + 0.02 < t < span["end"] - 0.02]
    # With the GIL held through the run the main thread could not tick inside it at all.
    assert len(inside) > 0.2 * (span["end"] - span["begin"] - 0.04) / 0.001
