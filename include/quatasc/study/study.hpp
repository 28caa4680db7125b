#pragma once
/// \file
/// quatasc::study — the comparison of solvers, redundancy resolutions and orientation
/// representations as a library: a typed Sweep, a RunPolicy, run() and write_report().
///
/// \code
/// quatasc::study::Sweep s = quatasc::study::Sweep::standard();  // the shipped task, the standard axes
/// s.solvers = {"active_set"};
/// s.resolutions = {"paper", "inertia"};                         // weightings and criteria
/// s.representations = {"quaternion"};
/// s.seeds = 4; s.first_seed = 1001; s.uncertainty_scale = 1.0;
/// s.validate();                                                  // std::invalid_argument naming the field
/// quatasc::study::RunPolicy policy; policy.jobs = 2;
/// quatasc::study::Results r = quatasc::study::run(s, policy);
/// double t = r.cells[0].metric("cycle_time_s");                  // median over the cell's successes [s]
/// quatasc::study::write_report(r, "results/compare");            // compare.csv, .md, .json and the plots
/// \endcode

#include <quatasc/study/journal.hpp>
#include <quatasc/study/merge.hpp>
#include <quatasc/study/metrics.hpp>
#include <quatasc/study/names.hpp>
#include <quatasc/study/pair_replay.hpp>
#include <quatasc/study/paired.hpp>
#include <quatasc/study/record.hpp>
#include <quatasc/study/report.hpp>
#include <quatasc/study/results.hpp>
#include <quatasc/study/run.hpp>
#include <quatasc/study/statistics.hpp>
#include <quatasc/study/sweep.hpp>
