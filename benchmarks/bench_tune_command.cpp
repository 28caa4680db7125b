// quatasc-bench tune: reads a tuning file, tunes its task file's parameters on the tuning
// seeds (resuming from the output folder's cache), writes the tuned task file, confirms it
// on the confirmation seeds and writes the report (quatasc::study::run_tune).

#include "bench_tune_command.hpp"

#include "bench_slurm.hpp"

#include <quatasc/study/tune_assembly.hpp>
#include <quatasc/study/tuning_file.hpp>

#include <boost/program_options.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <thread>

namespace quatasc::programs {

int command_tune(int argc, char** argv) {
  namespace po = boost::program_options;
  namespace fs = std::filesystem;
  std::string tuning_file, out, tuned_task;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  SlurmOptions slurm;
  slurm.shards = 1;
  po::options_description desc(
      "quatasc-bench tune TUNING_FILE --out DIR: tune a task file's parameters (docs/tuning.md)");
  desc.add_options()("help,h", "this help")("version", "print the program's name and quatasc's version, and exit")(
      "tuning", po::value(&tuning_file), "the tuning file (YAML, e.g. data/tuning/estop_fast.yaml)")(
      "out", po::value(&out)->required(), "output folder: tune.md, tune.json, the plot, the cache, the tuned task")(
      "tuned-task", po::value(&tuned_task),
      "where the tuned task file goes (default: <out>/<task>_tuned.yaml; relative file names are rewritten for "
      "its folder)")("jobs,j", po::value(&jobs)->default_value(jobs), "concurrent runs (threads)")(
      "restart", "ignore the output folder's cache (default: resume from it)")(
      "no-confirm", "skip the confirmation study on the confirmation seeds")("no-plot", "skip the convergence plot")(
      "quiet", "no progress line")("slurm", "submit the tune as one Slurm job (sbatch) instead of running it here")(
      "partition", po::value(&slurm.partition), "--slurm: the partition (default: the cluster's)")(
      "time", po::value(&slurm.time)->default_value(slurm.time), "--slurm: the job's time limit ([D-]HH:MM:SS)")(
      "cpus-per-task", po::value(&slurm.cpus_per_task)->default_value(slurm.cpus_per_task),
      "--slurm: the job's CPUs, the tune's --jobs")("dry-run", "--slurm: print the sbatch script, submit nothing")(
      "wait", "--slurm: wait for the job to end");
  po::positional_options_description pos;
  pos.add("tuning", 1);
  po::variables_map vm;
  po::store(po::command_line_parser(argc, argv).options(desc).positional(pos).run(), vm);
  if (vm.count("help")) {
    std::cout << desc;
    return 0;
  }
  po::notify(vm);
  if (tuning_file.empty()) throw std::invalid_argument("give a tuning file (quatasc-bench tune FILE --out DIR)");
  if (jobs < 1) throw std::invalid_argument("--jobs must be >= 1");
  if (!vm.count("slurm")) {
    for (const char* option : {"partition", "time", "cpus-per-task", "dry-run", "wait"})
      if (vm.count(option) && !vm[option].defaulted())
        throw std::invalid_argument(std::string("--") + option + ": only with --slurm");
  } else {
    if (!vm["jobs"].defaulted()) throw std::invalid_argument("--jobs: not with --slurm (the job's --cpus-per-task)");
    slurm.dry_run = vm.count("dry-run") > 0;
    slurm.wait = vm.count("wait") > 0;
    study::load_tuning_file(tuning_file);  // its errors before anything is submitted
    const auto absolute = [](const std::string& path) { return fs::absolute(path).lexically_normal().string(); };
    std::vector<std::string> args{absolute(tuning_file), "--out", absolute(out)};
    if (!tuned_task.empty()) args.insert(args.end(), {"--tuned-task", absolute(tuned_task)});
    for (const char* flag : {"restart", "no-confirm", "no-plot"})
      if (vm.count(flag)) args.push_back(std::string("--") + flag);
    return run_tune_on_slurm(args, slurm, absolute(out));
  }
  const study::TuningFile file = study::load_tuning_file(tuning_file);
  study::TuneRunOptions options;
  options.out_dir = out;
  options.tuned_task_path = tuned_task;
  options.jobs = jobs;
  options.resume = !vm.count("restart");
  options.confirm = !vm.count("no-confirm");
  options.write_plot = !vm.count("no-plot");
  options.progress = !vm.count("quiet");
  std::string command = "quatasc-bench tune";
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
  options.command_line = command;
  const study::TuneReport r = study::run_tune(file, options);
  const study::Score& a = r.result.start.score;
  const study::Score& b = r.result.best.score;
  std::printf("tune: %zu evaluations (%d computed); tuning seeds: score %.3f -> %.3f (%s), %d/%d -> %d/%d inserted\n",
              r.result.history.size(), r.result.computed, a.penalised, b.penalised,
              b.feasible ? "feasible" : "infeasible", a.successes, a.runs, b.successes, b.runs);
  if (r.confirmed)
    std::printf(
        "tune: confirmation seeds %llu-%llu: untuned %d/%d inserted, median %.2f s; tuned %d/%d, median %.2f s, "
        "peak force max %.1f N\n",
        static_cast<unsigned long long>(r.confirmation.seeds.first),
        static_cast<unsigned long long>(r.confirmation.seeds.last()), r.confirmation.untuned_score.successes,
        r.confirmation.untuned_score.runs, r.confirmation.untuned_score.cycle_time_median_s,
        r.confirmation.tuned_score.successes, r.confirmation.tuned_score.runs,
        r.confirmation.tuned_score.cycle_time_median_s, r.confirmation.tuned_score.peak_force_max_N);
  std::printf("tune: tuned task %s; report %s/tune.md\n", r.tuned_task_path.c_str(), out.c_str());
  return 0;
}

}  // namespace quatasc::programs
