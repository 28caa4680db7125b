#include <quatasc/assembly/plots.hpp>

#include <cstdio>
#include <fstream>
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

void plot_run(const std::string& dir) {
  const std::string script = dir + "/plots.gp";
  {
    std::ofstream f(script);
    if (!f) throw std::runtime_error(script + ": cannot open for writing");
    // Columns are addressed by their header names, so the script does not depend on the
    // number of joints in log.csv.
    f << "set datafile separator ','\n"
         "set terminal pngcairo size 1000,700 font 'Sans,11'\n"
         "set grid\n"
         "set key outside right top\n"
         "set xlabel 't [s]'\n"
         "log = '"
      << dir
      << "/log.csv'\n"
         "\n"
         "set output '"
      << dir
      << "/fig5_forces.png'\n"
         "set multiplot layout 2,1 title 'Forces in the task frame f1 and assembly state (cf. Fig. 5)'\n"
         "set ylabel 'force [N]'\n"
         "plot log using 't':'Fx' with lines lw 1.5 title 'F_x', \\\n"
         "     '' using 't':'Fy' with lines lw 1.5 title 'F_y', \\\n"
         "     '' using 't':'Fz' with lines lw 1.5 title 'F_z'\n"
         "set ylabel 'state'\n"
         "set yrange [0.5:6.5]\n"
         "set ytics 1\n"
         "plot log using 't':'state_number' with steps lw 2 title 'state'\n"
         "unset multiplot\n"
         "set autoscale y\n"
         "set ytics autofreq\n"
         "\n"
         "set output '"
      << dir
      << "/fig6_euler.png'\n"
         "set title 'ZYZ read-out of the feature quaternion Q (cf. Fig. 6)'\n"
         "set ylabel 'angle [deg]'\n"
         "plot log using 't':'phi_deg' with lines lw 1.5 title 'phi', \\\n"
         "     '' using 't':'theta_deg' with lines lw 1.5 title 'theta', \\\n"
         "     '' using 't':'psi_deg' with lines lw 1.5 title 'psi'\n"
         "\n"
         "set output '"
      << dir
      << "/fig7_redundant.png'\n"
         "set title 'Angular velocity about the button axis, the redundant direction (cf. Fig. 7)'\n"
         "set ylabel 'omega_z [rad/s]'\n"
         "plot log using 't':'omega_redundant' with lines lw 1.5 title 'omega about button axis'\n"
         "unset output\n";
  }
  run_gnuplot(script);
}

}  // namespace quatasc::assembly
