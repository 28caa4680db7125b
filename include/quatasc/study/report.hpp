#pragma once
/// \file
/// The report of a study: compare.csv (one row per run), compare.md (one aggregated row per
/// cell, and the paired comparisons), compare.json (provenance, cells, paired and runs) and
/// the plots (joint motion per resolution; q̇ and the ZYZ read-out per representation), all
/// from the results alone so that a merge reproduces them.

#include <ostream>
#include <string>

namespace quatasc::study {

struct Results;

/// Writes compare.csv, compare.md, compare.json and the PNG plots into `out_dir` (created).
/// The representation plots need the trace runs' logs: Results::trace_dir's are copied to
/// OUT_DIR/traces first (unless they are there already). Throws std::runtime_error
/// naming a file that cannot be written.
void write_report(const Results& results, const std::string& out_dir);

/// compare.json of `results`.
void write_json(std::ostream& out, const Results& results);
/// compare.md of `results`.
void write_markdown(std::ostream& out, const Results& results);

/// The table `compare` prints on the console: one line per cell with its success rate and
/// the medians of cycle time, base and wrist motion, ∫KE dt and QP time; every column as
/// wide as its longest entry or its title, so a long name (a registered backend, weighting
/// or representation) keeps the columns apart.
std::string console_table(const Results& results);

/// "" when every cell has at least kMinPairsForVerdict draws; otherwise the note that
/// compare.md and `compare`'s summary give: so few draws are a demonstration, not a study,
/// and (on a second line) the command of a study (`--seeds 500` on a fresh `--first-seed`).
std::string demonstration_note(const Results& results);

/// "2026-12-13, Release build, CPU model, N cores" — the run's provenance line.
std::string provenance();

}  // namespace quatasc::study
