#pragma once
/// \file
/// PNG figures of a run, drawn by gnuplot from the run's log.csv (the paper's Figs. 5–7).

#include <string>
#include <vector>

namespace quatasc::assembly {

/// The gnuplot script that plot_run() runs, reading `dir`/log.csv and writing the PNGs into
/// `dir`. `state_names` are the run's states by number (log.csv's state_number k is
/// state_names[k − 1]; a run passes its state machine's: the task file's states in file
/// order, then safe_stop): Fig. 5's state panel spans exactly these states (y from 0.5 to
/// n + 0.5) and labels each by name and number, so a task of any state count fits.
/// Throws std::invalid_argument for an empty `state_names`.
std::string run_plots_script(const std::string& dir, const std::vector<std::string>& state_names);

/// Writes `dir`/fig5_forces.png (forces in the task frame and the state against time),
/// `dir`/fig6_euler.png (the ZYZ read-out φ, θ, ψ of Q against time) and
/// `dir`/fig7_redundant.png (angular velocity about the button axis), from `dir`/log.csv,
/// whose states are `state_names` (run_plots_script()). The gnuplot script is kept as
/// `dir`/plots.gp. Throws std::runtime_error if gnuplot is missing or fails (its message is
/// included).
void plot_run(const std::string& dir, const std::vector<std::string>& state_names);

/// Runs gnuplot on `script_path`; throws std::runtime_error with gnuplot's output on failure.
void run_gnuplot(const std::string& script_path);

}  // namespace quatasc::assembly
