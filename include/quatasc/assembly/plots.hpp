#pragma once
/// \file
/// PNG figures of a run, drawn by gnuplot from the run's log.csv (the paper's Figs. 5–7).

#include <string>

namespace quatasc::assembly {

/// Writes `dir`/fig5_forces.png (forces in the task frame and the state against time),
/// `dir`/fig6_euler.png (the ZYZ read-out φ, θ, ψ of Q against time) and
/// `dir`/fig7_redundant.png (angular velocity about the button axis), from `dir`/log.csv.
/// The gnuplot script is kept as `dir`/plots.gp. Throws std::runtime_error if gnuplot is
/// missing or fails (its message is included).
void plot_run(const std::string& dir);

/// Runs gnuplot on `script_path`; throws std::runtime_error with gnuplot's output on failure.
void run_gnuplot(const std::string& script_path);

}  // namespace quatasc::assembly
