#include "bench_slurm.hpp"
#include <quatasc/assembly/extension.hpp>

#include <quatasc/study/journal.hpp>
#include <quatasc/study/study.hpp>
#include <quatasc/study/task_values.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace quatasc::programs {

namespace fs = std::filesystem;

void SlurmOptions::validate() const {
  if (shards < 1 || shards > 10000)
    throw std::invalid_argument("--shards: expected 1..10000, got " + std::to_string(shards));
  if (cpus_per_task < 1 || cpus_per_task > 1024)
    throw std::invalid_argument("--cpus-per-task: expected 1..1024, got " + std::to_string(cpus_per_task));
  if (max_running < 0) throw std::invalid_argument("--max-running: expected >= 0, got " + std::to_string(max_running));
  if (time.empty() || time.find_first_not_of("0123456789:-") != std::string::npos)
    throw std::invalid_argument("--time: expected Slurm's [D-]HH:MM:SS (or MM, MM:SS), got '" + time + "'");
  if (partition.find_first_of(" \t\n'\"\\$`") != std::string::npos)
    throw std::invalid_argument("--partition: '" + partition + "' is not a partition name");
}

namespace {

// One word for bash: single-quoted unless it is plainly safe.
std::string shell_word(const std::string& text) {
  if (!text.empty() &&
      text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./:=,@%+") ==
          std::string::npos)
    return text;
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

fs::path slurm_dir(const std::string& out_dir) { return fs::path(out_dir) / "slurm"; }

// sbatch --parsable [--wait] SCRIPT: the job id (printed as soon as the job is queued) and
// sbatch's exit status (with --wait: the highest exit status of the job's tasks).
std::pair<std::string, int> submit(const std::string& script_path, bool wait) {
  const std::string command =
      std::string("sbatch --parsable") + (wait ? " --wait " : " ") + shell_word(script_path) + " < /dev/null";
  std::fflush(nullptr);
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error("--slurm: cannot run sbatch");
  std::string job;
  char buf[256];
  while (std::fgets(buf, sizeof buf, pipe)) job += buf;
  const int status = pclose(pipe);
  job = job.substr(0, job.find_first_of(";\n"));
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (job.empty())
    throw std::runtime_error("--slurm: `" + command + "` submitted nothing (exit status " + std::to_string(code) +
                             (code == 127 ? ": sbatch not found; is Slurm installed?" : "") + ")");
  return {job, code};
}

void write_script(const std::string& script, const std::string& path) {
  std::ofstream f(path);
  if (!f || !(f << script)) throw std::runtime_error(path + ": cannot write");
}

// The extensions this program loaded (--extension), for the array tasks' own command lines.
std::string extension_words() {
  std::string out;
  for (const assembly::Extension& e : assembly::loaded_extensions()) out += " --extension " + shell_word(e.path);
  return out;
}

}  // namespace

std::string slurm_script(const study::Sweep& sweep, const SlurmOptions& o, const std::string& program,
                         const std::string& out_dir) {
  const std::string logs = slurm_dir(out_dir).string();
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# quatasc-bench compare --slurm: one array task per shard of the sweep. Task I runs shard I/" << o.shards
    << " into\n# shard_I; a task that runs again (a requeue after a preemption) resumes its shard.\n"
    << "#SBATCH --job-name=quatasc-compare\n"
    << "#SBATCH --array=0-" << o.shards - 1 << (o.max_running > 0 ? "%" + std::to_string(o.max_running) : "") << "\n"
    << "#SBATCH --cpus-per-task=" << o.cpus_per_task << "\n"
    << "#SBATCH --time=" << o.time << "\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  s << "#SBATCH --output=" << shell_word(logs + "/shard_%a.log") << "\n"
    << "set -u\n"
    << "shard=\"$SLURM_ARRAY_TASK_ID\"\n"
    << "dir=" << shell_word(out_dir) << "/shard_\"$shard\"\n"
    << "if [ -f \"$dir/sweep.csv\" ]; then\n"
    << "  " << shell_word(program) << " compare" << extension_words() << " --resume \"$dir\" --jobs " << o.cpus_per_task
    << " --quiet\n"
    << "else\n"
    << "  " << shell_word(program) << " compare" << extension_words() << " --task "
    << shell_word(fs::absolute(sweep.task_file).string()) << " \\\n    --solvers "
    << shell_word(study::comma_list(sweep.solvers)) << " --weightings "
    << shell_word(study::comma_list(sweep.resolutions)) << " --representations "
    << shell_word(study::comma_list(sweep.representations)) << " \\\n    --seeds " << sweep.seeds << " --first-seed "
    << sweep.first_seed << " --uncertainty-scale " << study::shortest_decimal(sweep.uncertainty_scale)
    << " \\\n    --shard \"$shard/" << o.shards << "\" --out \"$dir\" --jobs " << o.cpus_per_task << " --quiet\n"
    << "fi\n"
    << "status=$?\n"
    << "echo \"$status\" > " << shell_word(logs) << "/shard_\"$shard\".status\n"
    << "exit \"$status\"\n";
  return s.str();
}

int run_on_slurm(const study::Sweep& sweep, const SlurmOptions& o, const std::string& out_dir_given,
                 const std::string& command_line) {
  o.validate();
  const std::string out_dir = fs::absolute(out_dir_given).lexically_normal().string();
  const std::string program = fs::canonical("/proc/self/exe").string();
  const std::string script = slurm_script(sweep, o, program, out_dir);
  if (o.dry_run) {
    std::fputs(script.c_str(), stdout);
    return 0;
  }
  // A shard folder left by an earlier submission is resumed by its array task (a requeue,
  // or the same command again): that is right only for the same sweep, split the same way.
  const std::string commit = study::Origin::here().commit;
  for (int i = 0; i < o.shards; ++i) {
    const fs::path earlier = fs::path(out_dir) / ("shard_" + std::to_string(i)) / "sweep.csv";
    if (!fs::exists(earlier)) continue;
    const study::SweepFile was = study::read_sweep_file(earlier.string());
    std::string difference = study::sweep_difference(was, {sweep, i, o.shards, commit});
    if (difference.empty() && (was.shard_count != o.shards || was.shard_index != i))
      difference = "shard: '" + std::to_string(was.shard_index) + "/" + std::to_string(was.shard_count) + "' vs '" +
                   std::to_string(i) + "/" + std::to_string(o.shards) + "'";
    if (difference.empty() && (was.sweep.seeds != sweep.seeds || was.sweep.first_seed != sweep.first_seed))
      difference = "seeds: " + std::to_string(was.sweep.seeds) + " from " + std::to_string(was.sweep.first_seed) +
                   " vs " + std::to_string(sweep.seeds) + " from " + std::to_string(sweep.first_seed);
    if (!difference.empty())
      throw std::invalid_argument("--slurm: " + earlier.string() + " is of another sweep (" + difference +
                                  "): its array task would resume that one; give another --out, or remove it");
  }
  const fs::path logs = slurm_dir(out_dir);
  fs::create_directories(logs);
  const std::string script_path = (logs / "compare.sbatch").string();
  write_script(script, script_path);
  for (int i = 0; i < o.shards; ++i) fs::remove(logs / ("shard_" + std::to_string(i) + ".status"));
  const auto [job, code] = submit(script_path, o.wait);
  std::printf("compare --slurm: job array %s, %d shards; script %s, logs %s/shard_I.log\n", job.c_str(), o.shards,
              script_path.c_str(), logs.string().c_str());
  std::vector<std::string> shard_dirs;
  for (int i = 0; i < o.shards; ++i)
    shard_dirs.push_back((fs::path(out_dir) / ("shard_" + std::to_string(i))).string());
  if (!o.wait) {
    std::printf("  when it ends: %s merge", program.c_str());
    for (const auto& d : shard_dirs) std::printf(" %s", d.c_str());
    std::printf(" --out %s\n", out_dir.c_str());
    return 0;
  }
  // sbatch --wait exits with the highest exit status of the tasks; each task's own is in
  // its status file (none: the task never ended, e.g. killed at its time limit).
  int failed = 0;
  for (int i = 0; i < o.shards; ++i) {
    const fs::path status_file = logs / ("shard_" + std::to_string(i) + ".status");
    std::ifstream f(status_file);
    std::string text;
    std::getline(f, text);
    if (f && text == "0" && fs::exists(fs::path(shard_dirs[i]) / "compare.csv")) continue;
    ++failed;
    std::fprintf(stderr, "compare --slurm: shard %d/%d (array task %s_%d) failed (%s); its log: %s/shard_%d.log\n", i,
                 o.shards, job.c_str(), i,
                 text.empty() ? "no exit status: the task did not end" : ("exit status " + text).c_str(),
                 logs.string().c_str(), i);
  }
  if (failed > 0) {
    std::fprintf(stderr, "compare --slurm: %d of %d shards failed; nothing merged (sbatch exit status %d)\n", failed,
                 o.shards, code);
    return 1;
  }
  study::Results merged = study::merge_directories(shard_dirs, out_dir);
  merged.origin.command_line = command_line;
  study::write_report(merged, out_dir);
  std::printf("compare --slurm: %d shards merged -> %s/{compare.csv, compare.md, compare.json, *.png}\n", o.shards,
              out_dir.c_str());
  std::fputs(study::console_table(merged).c_str(), stdout);
  return 0;
}

std::string tune_slurm_script(const std::vector<std::string>& tune_args, const SlurmOptions& o,
                              const std::string& program, const std::string& out_dir) {
  const std::string logs = slurm_dir(out_dir).string();
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# quatasc-bench tune --slurm: the tune as one job (its evaluations follow each other; each one's runs\n"
    << "# use the job's CPUs). A job that runs again (a requeue) resumes from the output folder's cache.\n"
    << "#SBATCH --job-name=quatasc-tune\n"
    << "#SBATCH --cpus-per-task=" << o.cpus_per_task << "\n"
    << "#SBATCH --time=" << o.time << "\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  s << "#SBATCH --output=" << shell_word(logs + "/tune.log") << "\n"
    << "set -u\n"
    << shell_word(program) << " tune";
  for (const std::string& a : tune_args) s << " " << shell_word(a);
  s << " --jobs " << o.cpus_per_task << " --quiet\n"
    << "status=$?\n"
    << "echo \"$status\" > " << shell_word(logs + "/tune.status") << "\n"
    << "exit \"$status\"\n";
  return s.str();
}

int run_tune_on_slurm(const std::vector<std::string>& tune_args, const SlurmOptions& o, const std::string& out_dir) {
  o.validate();
  if (o.shards != 1 || o.max_running != 0)
    throw std::invalid_argument(
        "tune --slurm: one job (the evaluations follow each other): no --shards or --max-running");
  const std::string program = fs::canonical("/proc/self/exe").string();
  const std::string script = tune_slurm_script(tune_args, o, program, out_dir);
  if (o.dry_run) {
    std::fputs(script.c_str(), stdout);
    return 0;
  }
  const fs::path logs = slurm_dir(out_dir);
  fs::create_directories(logs);
  const std::string script_path = (logs / "tune.sbatch").string();
  write_script(script, script_path);
  fs::remove(logs / "tune.status");
  const auto [job, code] = submit(script_path, o.wait);
  std::printf("tune --slurm: job %s; script %s, log %s/tune.log\n", job.c_str(), script_path.c_str(),
              logs.string().c_str());
  if (!o.wait) return 0;
  std::ifstream f(logs / "tune.status");
  std::string text;
  std::getline(f, text);
  if (text != "0") {
    std::fprintf(stderr, "tune --slurm: job %s failed (%s); its log: %s/tune.log\n", job.c_str(),
                 text.empty() ? "no exit status: the job did not end" : ("exit status " + text).c_str(),
                 logs.string().c_str());
    return 1;
  }
  std::printf("tune --slurm: done; report %s/tune.md (sbatch exit status %d)\n", out_dir.c_str(), code);
  return 0;
}

}  // namespace quatasc::programs
