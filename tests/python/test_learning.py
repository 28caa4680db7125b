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


def test_baseline_series_and_bad_options():
    with pytest.raises(ValueError, match="learn: needs repeat=N"):
        quatasc.assembly.run(learn=True)
    with pytest.raises(ValueError, match="repeat: expected N >= 1"):
        quatasc.assembly.run(repeat=0)
    r = quatasc.assembly.run(max_time=1.0, repeat=2)  # two short baseline runs
    assert [x["used_learning"] for x in r.repetitions] == [False, False]
    assert all(math.isnan(x["hole_error_mm"]) for x in r.repetitions)
