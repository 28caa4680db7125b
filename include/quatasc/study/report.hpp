#pragma once
/// \file
/// The comparison report: compare.md (one aggregated row per cell), compare.json (rows and
/// cells) and the plots (joint motion per weighting; q̇ and the ZYZ read-out per
/// representation), all computed from the rows alone so a merge reproduces them.

#include <quatasc/study/table.hpp>

#include <string>

namespace quatasc::bench {

/// One aggregated row per (solver, weighting, representation), in order of appearance.
Table aggregate_cells(const Table& rows);

/// Writes compare.md, compare.json and the PNG plots into out_dir.
void write_report(const Table& rows, const std::string& out_dir);

/// The text of compare.json for `rows`: provenance, cells, paired and runs (what
/// quatasc.assembly.compare returns, parsed).
std::string compare_json(const Table& rows);

/// The table `compare` prints on the console: one line per cell of `cells`
/// (aggregate_cells()) with its success rate and the medians of cycle time, base and wrist
/// motion, ∫KE dt and QP time; every column as wide as its longest entry or its title, so a
/// long name (a registered backend, weighting or representation) keeps the columns apart.
std::string console_table(const Table& cells);

/// "" when every cell of `rows` has at least kMinPairsForVerdict draws; otherwise the note
/// that compare.md and `compare`'s summary give: so few draws are a demonstration, not a
/// study, and (on a second line) the command of a study (`--seeds 500` on a fresh `--first-seed`).
std::string demonstration_note(const Table& rows);

/// "2026-12-13, Release build, <cpu model>, <n> cores" — the run's provenance line.
std::string provenance();

}  // namespace quatasc::bench
