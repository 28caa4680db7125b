"""quatasc.assembly.run(..., repeat=N, learn=True): the series of `quatasc-bench run --repeat N
--learn` at one case pose (docs/learning.md): the second repetition starts from the located
hole, and the options are checked."""
import math

import pytest

import quatasc


def test_learning_series_locates_the_hole():
    r = quatasc.assembly.run(case_offset=[1.0, -1.5, 1.0], seed=7, repeat=2, learn=True)
    assert [x["repetition"] for x in r.repetitions] == [1, 2]
    first, second = r.repetitions
    assert first["summary"]["success"] and second["summary"]["success"]
    assert not first["used_learning"] and second["used_learning"]
    # The case moved by (1, -1.5) mm and 1 deg about its centre, 20 mm from the hole.
    assert second["true_hole_mm"] == pytest.approx((0.997, -1.151), abs=1e-3)
    assert second["hole_offset_mm"] == pytest.approx(second["true_hole_mm"], abs=0.5)
    assert second["hole_error_mm"] < 0.5
    assert second["start_height_mm"] < 15.0  # the task's start is 15 mm above the face
    assert second["summary"]["cycle_time_s"] < first["summary"]["cycle_time_s"] - 0.5
    assert "| 2 | 1/1 |" in r.table
    # Speed adaptation: every speed state was within its margin, so its factor grew.
    assert first["speed_factors"]["reorient"] == 1.0
    assert second["speed_factors"] == pytest.approx(
        {"go_to_start": 1.25, "search": 1.25, "reorient": 1.25, "release": 1.25})
    assert second["margin_violations"] == []
    assert math.isnan(first["dwells_s"]["centre"]) and 0.2 < second["dwells_s"]["centre"] < 3.0
    assert second["summary"]["peak_force_N"] < 30.0


def test_without_speedup_and_dwell():
    r = quatasc.assembly.run(case_offset=[1.0, -1.5, 1.0], seed=7, repeat=2, learn=True, speedup=False, dwell=False)
    second = r.repetitions[1]
    assert second["summary"]["success"]
    assert second["speed_factors"]["reorient"] == 1.0
    assert math.isnan(second["dwells_s"]["centre"])
    # centre ends on its 3 s timer, reorient at the task's 0.5/s: as the task says.
    t = {x["state"]: x["s"] for x in second["summary"]["time_in_state_s"]}
    assert t["centre"] == pytest.approx(3.0, abs=0.01)
    assert t["reorient"] > 6.5


def test_baseline_series_and_bad_options():
    with pytest.raises(ValueError, match="learn: needs repeat=N"):
        quatasc.assembly.run(learn=True)
    with pytest.raises(ValueError, match="speedup: only with learn=True"):
        quatasc.assembly.run(repeat=2, speedup=False)
    with pytest.raises(ValueError, match="repeat: expected N >= 1"):
        quatasc.assembly.run(repeat=0)
    r = quatasc.assembly.run(max_time=1.0, repeat=2)  # two short baseline runs
    assert [x["used_learning"] for x in r.repetitions] == [False, False]
    assert all(math.isnan(x["hole_error_mm"]) for x in r.repetitions)
