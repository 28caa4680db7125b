#include <quatasc/study/run.hpp>

#include <quatasc/assembly/runner.hpp>
#include <quatasc/assembly/task_file.hpp>
#include <quatasc/controller/redundancy_registry.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

namespace quatasc::study {

namespace fs = std::filesystem;

void RunPolicy::validate() const {
  if (jobs < 0 || jobs > 1024)
    throw FieldError("jobs", "expected 1..1024 (0: one per core), got " + std::to_string(jobs));
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count)
    throw FieldError(
        "shard", "expected 0 <= I < N, got '" + std::to_string(shard_index) + "/" + std::to_string(shard_count) + "'");
}

assembly::RunSummary run_one(const Sweep& sweep, const RunSpec& spec) {
  assembly::RunOptions run;
  run.task_file = sweep.task_file;
  run.task_text = sweep.task_text;
  run.solver = spec.solver;
  // The redundancy axis: a weighting M, or a criterion with the task file's M.
  if (controller::has_criterion(spec.resolution))
    run.redundancy = {spec.resolution};
  else
    run.weighting = spec.resolution;
  run.representation = spec.representation;
  run.seed = spec.seed;
  run.draw_uncertainty = true;
  run.uncertainty_scale = spec.uncertainty_scale;
  run.out_dir = spec.trace_dir;
  run.write_log = !spec.trace_dir.empty();
  run.write_plots = false;
  return assembly::run_assembly(run);
}

namespace {

// The joints of the sweep's robot (the task file's URDF chain: IRB140 6, Panda 7), the width
// of the motion_joint_* columns. A task file or URDF that does not load is the sweep's error
// (its message names the file and line), before any run starts.
int task_joint_count(const Sweep& sweep) {
  std::string base = std::filesystem::path(sweep.task_file).parent_path().string();
  const assembly::TaskSpec spec =
      sweep.task_text.empty() ? assembly::load_task_file(sweep.task_file)
                              : assembly::parse_task(sweep.task_text, sweep.task_file, base.empty() ? "." : base);
  return robot::load_urdf(spec.robot.urdf, spec.robot.base_link, spec.robot.tip_link).dof();
}

std::string clock_text(double seconds) {
  const int s = static_cast<int>(seconds + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02d:%02d", s / 60, s % 60);
  return buf;
}

class Progress {
 public:
  Progress(bool on, std::size_t total) : on_(on), total_(total), start_(std::chrono::steady_clock::now()) {}
  void one_done() {
    ++done_;
    if (!on_) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_);
    std::fprintf(stderr, "\rcompare: %zu/%zu runs (%3.0f%%)  elapsed %s  eta %s ", done_, total_,
                 100.0 * static_cast<double>(done_) / static_cast<double>(total_), clock_text(elapsed).c_str(),
                 clock_text(eta).c_str());
    std::fflush(stderr);
  }
  ~Progress() {
    if (on_) std::fprintf(stderr, "\n");
  }

 private:
  bool on_;
  std::size_t total_, done_ = 0;
  std::chrono::steady_clock::time_point start_;
};

// kThreads: `jobs` workers take the next run in order. A backend that does not declare
// qp::Capabilities::thread_safe (Ipopt: MUMPS keeps process-wide state) runs one at a time.
std::vector<Run> run_in_threads(const Sweep& sweep, const std::vector<RunSpec>& mine, int jobs, int joints,
                                const RunFunction& runner, Progress& progress) {
  std::set<std::string> serial;
  for (const auto& solver : sweep.solvers)
    if (!quatasc::solvers::make(solver)->capabilities().thread_safe) serial.insert(solver);
  std::vector<Run> out(mine.size());
  std::atomic<std::size_t> next{0};
  std::mutex serial_mutex, progress_mutex;
  const auto work = [&] {
    for (std::size_t k = next++; k < mine.size(); k = next++) {
      const RunSpec& spec = mine[k];
      try {
        std::unique_lock<std::mutex> lock(serial_mutex, std::defer_lock);
        if (serial.count(spec.solver)) lock.lock();
        out[k] = make_run(spec, runner(sweep, spec), joints);
      } catch (const std::exception& e) {
        out[k] = failed_run(spec, std::string("error: ") + e.what(), joints);
      }
      const std::lock_guard<std::mutex> lock(progress_mutex);
      progress.one_done();
    }
  };
  const int workers = std::max(1, std::min(jobs, static_cast<int>(mine.size())));
  std::vector<std::thread> threads;
  for (int i = 1; i < workers; ++i) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  return out;
}

// A scratch folder for the children's rows, removed with this object.
struct ScratchDir {
  std::string path;
  ScratchDir() {
    std::string pattern = (fs::temp_directory_path() / "quatasc-study-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("study: cannot create a temporary folder");
    path = pattern;
  }
  ~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

// kProcesses: one child per run, at most `jobs` at a time; a child writes its row as
// compare.csv's row (the numbers a Run holds), read back when it exits.
std::vector<Run> run_in_processes(const Sweep& sweep, const std::vector<RunSpec>& mine, int jobs, int joints,
                                  const RunFunction& runner, Progress& progress) {
  const ScratchDir rows_dir;
  const auto row_file = [&](const RunSpec& spec) {
    return (fs::path(rows_dir.path) / (std::to_string(spec.index) + ".csv")).string();
  };
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, done = 0;
  std::vector<std::string> crash_reason(mine.size());
  while (done < mine.size()) {
    while (next < mine.size() && static_cast<int>(running.size()) < jobs) {
      std::fflush(nullptr);
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error("study: fork failed");
      if (pid == 0) {
        // Child: one run, its row written to a file; the exit code says if it got that far.
        int code = 0;
        const RunSpec& spec = mine[next];
        Run row;
        try {
          row = make_run(spec, runner(sweep, spec), joints);
        } catch (const std::exception& e) {
          row = failed_run(spec, std::string("error: ") + e.what(), joints);
        }
        try {
          write_csv(runs_table({row}, joints), row_file(spec));
        } catch (...) {
          code = 3;
        }
        std::fflush(nullptr);
        _exit(code);
      }
      running[pid] = next++;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) throw std::runtime_error("study: waitpid failed");
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t k = it->second;
    running.erase(it);
    if (WIFSIGNALED(status))
      crash_reason[k] = "crashed (signal " + std::to_string(WTERMSIG(status)) + ")";
    else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      crash_reason[k] = "run process failed (exit " + std::to_string(WEXITSTATUS(status)) + ")";
    ++done;
    progress.one_done();
  }
  std::vector<Run> out;
  for (std::size_t k = 0; k < mine.size(); ++k) {
    if (!crash_reason[k].empty()) {
      out.push_back(failed_run(mine[k], crash_reason[k], joints));
      continue;
    }
    int file_joints = 0;
    std::vector<Run> one = runs_of_table(read_csv(row_file(mine[k])), &file_joints);
    if (one.size() != 1 || file_joints != joints) throw std::runtime_error(row_file(mine[k]) + ": malformed run row");
    out.push_back(std::move(one.front()));
  }
  return out;
}

}  // namespace

Results run(const Sweep& sweep, const RunPolicy& policy, const RunFunction& runner) {
  policy.validate();
  std::vector<RunSpec> mine;
  for (RunSpec& spec : sweep.grid()) {
    if (spec.index % policy.shard_count != policy.shard_index) continue;
    // One time-series trace per representation (first solver, first resolution, first
    // seed) feeds the representation plots; other runs keep only their summary.
    if (!policy.trace_dir.empty() && spec.resolution == sweep.resolutions.front() &&
        spec.solver == sweep.solvers.front() && spec.seed == sweep.first_seed)
      spec.trace_dir = (fs::path(policy.trace_dir) / spec.representation).string();
    mine.push_back(spec);
  }
  const int joints = task_joint_count(sweep);
  const int jobs = policy.jobs > 0 ? policy.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<Run> runs;
  {
    Progress progress(policy.progress && !mine.empty(), mine.size());
    runs = policy.execution == Execution::kThreads ? run_in_threads(sweep, mine, jobs, joints, runner, progress)
                                                   : run_in_processes(sweep, mine, jobs, joints, runner, progress);
  }
  return summarize(std::move(runs), joints, policy.trace_dir);
}

}  // namespace quatasc::study
