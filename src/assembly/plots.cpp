#include <quatasc/assembly/plots.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace quatasc::assembly {

void run_gnuplot(const std::string& script_path) {
  const std::string command = "gnuplot '" + script_path + "' 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("cannot start gnuplot for " + script_path);
  std::string output;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
  const int status = pclose(pipe);
  if (status != 0) throw std::runtime_error("gnuplot failed on " + script_path + " (is gnuplot installed?): " + output);
}

namespace {

// A gnuplot single-quoted string: a quote inside is doubled.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += (c == '\'') ? std::string("''") : std::string(1, c);
  return out + "'";
}

// Displayed characters of a UTF-8 string (continuation bytes do not count).
std::size_t display_width(const std::string& text) {
  std::size_t n = 0;
  for (const char c : text) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return n;
}

}  // namespace

std::string run_plots_script(const std::string& dir, const std::vector<std::string>& state_names) {
  if (state_names.empty()) throw std::invalid_argument("run_plots_script: a task has at least one state");
  // The state panel spans the task's states (the shipped task has 8, the paper's 6), each
  // tic labelled "name (k)" with k the task-file number that log.csv's state_number holds.
  std::string tics;
  std::size_t widest = 0;
  for (std::size_t k = 0; k < state_names.size(); ++k) {
    const std::string label = state_names[k] + " (" + std::to_string(k + 1) + ")";
    widest = std::max(widest, display_width(label));
    tics += (k ? ", " : "") + quoted(label) + " " + std::to_string(k + 1);
  }
  // Both panels get the margins of the widest state label (and of the keys), so that their
  // time axes line up.
  const std::string margins = "set lmargin " + std::to_string(widest + 5) + "\nset rmargin 14\n";
  std::ostringstream f;
  // Columns are addressed by their header names, so the script does not depend on the
  // number of joints in log.csv.
  f << "set datafile separator ','\n"
       "set terminal pngcairo size 1000,700 font 'Sans,11'\n"
       "set grid\n"
       "set key outside right top\n"
       "set xlabel 't [s]'\n"
       "log = "
    << quoted(dir + "/log.csv")
    << "\n"
       "\n"
       "set output "
    << quoted(dir + "/fig5_forces.png")
    << "\n"
       "set multiplot layout 2,1 title 'Forces in the task frame f1 and assembly state (cf. Fig. 5)'\n"
    << margins
    << "set ylabel 'force [N]'\n"
       "plot log using 't':'Fx' with lines lw 1.5 title 'F_x', \\\n"
       "     '' using 't':'Fy' with lines lw 1.5 title 'F_y', \\\n"
       "     '' using 't':'Fz' with lines lw 1.5 title 'F_z'\n"
       "set ylabel 'state'\n"
       "set yrange [0.5:"
    << state_names.size()
    << ".5]\n"
       // noenhanced: an underscore in a state name is not a subscript.
       "set ytics noenhanced ("
    << tics
    << ")\n"
       "plot log using 't':'state_number' with steps lw 2 title 'state'\n"
       "unset multiplot\n"
       "unset lmargin\n"
       "unset rmargin\n"
       "set autoscale y\n"
       "set ytics enhanced autofreq\n"
       "\n"
       "set output "
    << quoted(dir + "/fig6_euler.png")
    << "\n"
       "set title 'ZYZ read-out of the feature quaternion Q (cf. Fig. 6)'\n"
       "set ylabel 'angle [deg]'\n"
       "plot log using 't':'phi_deg' with lines lw 1.5 title 'phi', \\\n"
       "     '' using 't':'theta_deg' with lines lw 1.5 title 'theta', \\\n"
       "     '' using 't':'psi_deg' with lines lw 1.5 title 'psi'\n"
       "\n"
       "set output "
    << quoted(dir + "/fig7_redundant.png")
    << "\n"
       "set title 'Angular velocity about the button axis, the redundant direction (cf. Fig. 7)'\n"
       "set ylabel 'omega_z [rad/s]'\n"
       "plot log using 't':'omega_redundant' with lines lw 1.5 title 'omega about button axis'\n"
       "unset output\n";
  return f.str();
}

void plot_run(const std::string& dir, const std::vector<std::string>& state_names) {
  const std::string script = dir + "/plots.gp";
  {
    std::ofstream f(script);
    if (!f) throw std::runtime_error(script + ": cannot open for writing");
    f << run_plots_script(dir, state_names);
    if (!f) throw std::runtime_error(script + ": write failed");
  }
  run_gnuplot(script);
}

}  // namespace quatasc::assembly
