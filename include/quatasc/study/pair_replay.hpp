#pragma once
/// \file
/// The most different pair of a sweep, side by side in one replay page: the two runs of one
/// draw (seed) whose outcomes differ most, run again with their logs and written as
/// `quatasc-bench replay A B` writes them (`docs/replay.md#replay-compare`).

#include <quatasc/study/results.hpp>
#include <quatasc/study/sweep.hpp>

#include <optional>
#include <string>

namespace quatasc::study {

/// Two runs of one draw (the same seed and uncertainty scale) in two cells.
struct RunPair {
  Run a, b;  ///< a: the run that inserted when only one did, else the one with the shorter cycle time
  /// true: one inserted and the other failed; false: both inserted (or both failed)
  bool outcomes_differ = false;
  double cycle_time_difference_s = 0.0;  ///< |b − a| of cycle_time_s [s]; 0 where one is not finite
};

/// The pair of runs of one draw that differ most: among the pairs of runs of the same seed
/// in different cells (crashed runs left out), a pair where one run inserted and the other
/// failed comes before any pair of two insertions, and a pair of two insertions before a
/// pair of two failures; within each kind, the larger cycle-time difference first; then the
/// first in the sweep's order (run index). Empty when no draw was run by two cells.
std::optional<RunPair> most_different_pair(const std::vector<Run>& runs);

/// What write_pair_replay wrote.
struct PairReplay {
  RunPair pair;
  std::string dir_a, dir_b;  ///< the reruns' folders (log.csv, summary.json, replay.html of each)
  std::string page;          ///< the side-by-side replay.html; empty when none was written
  /// "" when the reruns reproduced both runs (outcome, reason and cycle time as compare.csv
  /// holds them); else what differs, or why there is no page (no viewer, a run that threw).
  std::string note;
};

/// Runs the pair's two runs again (the same task, cell and seed: the runs are
/// deterministic) with their logs into `OUT_DIR/most_different/<solver>_<resolution>_<representation>_seed<N>/`, and writes
/// OUT_DIR/most_different/replay.html showing both. Without a viewer (no replay template)
/// it runs nothing and says so in the note. Never throws for a run that fails or throws:
/// the note says what happened.
PairReplay write_pair_replay(const Sweep& sweep, const RunPair& pair, const std::string& out_dir);

/// The section of compare.md that says which pair differs most, why, and where its page is
/// (paths relative to OUT_DIR).
std::string pair_replay_markdown(const PairReplay& replay, const std::string& out_dir);

}  // namespace quatasc::study
