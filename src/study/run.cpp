#include <quatasc/study/run.hpp>

#include <quatasc/assembly/runner.hpp>
#include <quatasc/assembly/task_file.hpp>
#include <quatasc/controller/redundancy_registry.hpp>
#include <quatasc/robot/urdf.hpp>
#include <quatasc/solvers/registry/registry.hpp>
#include <quatasc/study/journal.hpp>

#ifdef __linux__
#include <sys/prctl.h>
#endif
#include <csignal>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

namespace quatasc::study {

namespace fs = std::filesystem;

void RunPolicy::validate() const {
  if (jobs < 0 || jobs > 1024)
    throw FieldError("jobs", "expected 1..1024 (0: one per core), got " + std::to_string(jobs));
  if (crash_retries < 0 || crash_retries > 10)
    throw FieldError("crash_retries", "expected 0..10, got " + std::to_string(crash_retries));
  if (resume && rows_file.empty()) throw FieldError("resume", "needs a rows_file to resume from");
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
  const assembly::TaskSpec spec = sweep.task_text.empty()
                                      ? assembly::load_task_file(sweep.task_file)
                                      : assembly::parse_task_as_file(sweep.task_text, sweep.task_file);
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

// What a sweep stopped by its rows file says: the write error (it names the file), and how
// far the sweep got.
std::string stopped_sweep_message(const std::string& error, int recorded, std::size_t runs) {
  return error + "; the sweep stopped with " + std::to_string(recorded) + " of its " + std::to_string(runs) +
         " runs recorded there";
}

// kThreads: `jobs` workers take the next run in order. A backend that does not declare
// qp::Capabilities::thread_safe (Ipopt: MUMPS keeps process-wide state) runs one at a time.
std::vector<Run> run_in_threads(const Sweep& sweep, const std::vector<RunSpec>& mine, int jobs, int joints,
                                const RunFunction& runner, Progress& progress, RowJournal* journal) {
  std::set<std::string> serial;
  for (const auto& solver : sweep.solvers)
    if (!quatasc::solvers::make(solver)->capabilities().thread_safe) serial.insert(solver);
  std::vector<Run> out(mine.size());
  std::atomic<std::size_t> next{0};
  std::mutex serial_mutex, progress_mutex;
  // A rows file that cannot be written stops the sweep: no worker starts another run, and the
  // error leaves run() once every worker has returned (an exception escaping a std::thread
  // would end the process).
  std::atomic<bool> stop{false};
  std::atomic<int> recorded{0};
  std::string journal_error;  // the first one, under progress_mutex
  const auto work = [&] {
    for (std::size_t k = next++; k < mine.size() && !stop; k = next++) {
      const RunSpec& spec = mine[k];
      try {
        std::unique_lock<std::mutex> lock(serial_mutex, std::defer_lock);
        if (serial.count(spec.solver)) lock.lock();
        out[k] = make_run(spec, runner(sweep, spec), joints);
      } catch (const std::exception& e) {
        out[k] = failed_run(spec, std::string("error: ") + e.what(), joints);
      }
      if (journal) {
        try {
          journal->append(out[k]);
          ++recorded;
        } catch (const std::exception& e) {
          const std::lock_guard<std::mutex> lock(progress_mutex);
          if (!stop.exchange(true)) journal_error = e.what();
          return;
        }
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
  if (stop) throw std::runtime_error(stopped_sweep_message(journal_error, recorded, mine.size()));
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

// What ended a child that left no usable row, or "" for a clean exit.
std::string crash_status(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = sigabbrev_np(sig);
    return "signal " + std::to_string(sig) + (name ? std::string(" (SIG") + name + ")" : std::string());
  }
  if (!WIFEXITED(status)) return "stopped";
  if (WEXITSTATUS(status) != 0) return "exit status " + std::to_string(WEXITSTATUS(status));
  return "";
}

// kProcesses: one child per run, at most `jobs` at a time; a child writes its row as
// compare.csv's row (the numbers a Run holds), read back as soon as it exits and appended
// to the rows file. A child that crashes or leaves no row runs again (`retries` times);
// then its run is a crashed run.
std::vector<Run> run_in_processes(const Sweep& sweep, const std::vector<RunSpec>& mine, int jobs, int joints,
                                  const RunFunction& runner, Progress& progress, RowJournal* journal, int retries) {
  const ScratchDir rows_dir;
  const auto row_file = [&](std::size_t k, int attempt) {
    return (fs::path(rows_dir.path) / (std::to_string(mine[k].index) + "_" + std::to_string(attempt) + ".csv"))
        .string();
  };
  std::vector<Run> out(mine.size());
  std::vector<int> attempts(mine.size(), 0);
  std::vector<std::size_t> queue;  // runs to start, next one last
  for (std::size_t k = mine.size(); k-- > 0;) queue.push_back(k);
  std::map<pid_t, std::size_t> running;
  // Ends the children still running (their rows could not be kept) before an error leaves.
  const auto stop_children = [&running] {
    for (const auto& child : running) kill(child.first, SIGKILL);
    for (const auto& child : running) waitpid(child.first, nullptr, 0);
    running.clear();
  };
  std::size_t done = 0;
  int recorded = 0;
  while (done < mine.size()) {
    while (!queue.empty() && static_cast<int>(running.size()) < jobs) {
      const std::size_t k = queue.back();
      queue.pop_back();
      const int attempt = attempts[k]++;
      std::fflush(nullptr);
      const pid_t parent = getpid();
      const pid_t pid = fork();
      if (pid < 0) {
        stop_children();
        throw std::runtime_error("study: fork failed");
      }
      if (pid == 0) {
#ifdef __linux__
        // A sweep killed (SIGKILL, a scheduler's time limit) takes its runs with it: no
        // orphan keeps computing a row nobody reads.
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() != parent) _exit(1);  // the sweep died before prctl took effect
#endif
        // Child: one run, its row written to a file; the exit code says if it got that far.
        int code = 0;
        const RunSpec& spec = mine[k];
        Run row;
        try {
          row = make_run(spec, runner(sweep, spec), joints);
        } catch (const std::exception& e) {
          row = failed_run(spec, std::string("error: ") + e.what(), joints);
        }
        try {
          write_csv(runs_table({row}, joints), row_file(k, attempt));
        } catch (...) {
          code = 3;
        }
        std::fflush(nullptr);
        _exit(code);
      }
      running[pid] = k;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      stop_children();
      throw std::runtime_error("study: waitpid failed");
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t k = it->second;
    running.erase(it);
    std::string crash = crash_status(status);
    if (crash.empty()) {
      try {
        int file_joints = 0;
        std::vector<Run> one = runs_of_table(read_csv(row_file(k, attempts[k] - 1)), &file_joints);
        if (one.size() != 1 || file_joints != joints || one.front().index != mine[k].index)
          crash = "a malformed row";
        else
          out[k] = std::move(one.front());
      } catch (const std::runtime_error&) {
        crash = "no row";
      }
    }
    if (!crash.empty()) {
      if (attempts[k] <= retries) {
        queue.push_back(k);  // the retry starts next
        continue;
      }
      out[k] = failed_run(mine[k], "crashed (" + crash + ") on " + std::to_string(attempts[k]) + " tries", joints);
      out[k].crashed = true;
    }
    if (journal) {
      try {
        journal->append(out[k]);
        ++recorded;
      } catch (const std::exception& e) {
        stop_children();
        throw std::runtime_error(stopped_sweep_message(e.what(), recorded, mine.size()));
      }
    }
    ++done;
    progress.one_done();
  }
  return out;
}

}  // namespace

namespace {

// The runs an earlier attempt of this shard finished (its rows file), checked against the
// grid: a row of a run this sweep does not have belongs to another sweep.
std::map<int, Run> finished_runs(const std::string& rows_file, const std::vector<RunSpec>& mine, int joints,
                                 int* truncated) {
  std::map<int, Run> done;
  if (!fs::exists(rows_file)) return done;
  JournalRows rows = read_journal(rows_file, joints);
  *truncated = rows.truncated;
  std::map<int, const RunSpec*> by_index;
  for (const RunSpec& spec : mine) by_index[spec.index] = &spec;
  for (Run& r : rows.runs) {
    const auto it = by_index.find(r.index);
    if (it == by_index.end() || it->second->solver != r.solver || it->second->resolution != r.resolution ||
        it->second->representation != r.representation || it->second->seed != r.seed)
      throw std::runtime_error(rows_file + ": run " + std::to_string(r.index) + " (" + r.solver + " / " + r.resolution +
                               " / " + r.representation + ", seed " + std::to_string(r.seed) +
                               ") is not a run of this sweep's shard; resume the sweep that wrote it");
    done.emplace(r.index, std::move(r));  // a row twice (it cannot be, but) counts once
  }
  return done;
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
  int truncated = 0;
  std::map<int, Run> done;
  if (policy.resume) done = finished_runs(policy.rows_file, mine, joints, &truncated);
  std::vector<RunSpec> todo;
  for (const RunSpec& spec : mine)
    if (!done.count(spec.index)) todo.push_back(spec);
  std::unique_ptr<RowJournal> journal;
  if (!policy.rows_file.empty()) journal = std::make_unique<RowJournal>(policy.rows_file, joints);
  std::vector<Run> ran;
  {
    Progress progress(policy.progress && !todo.empty(), todo.size());
    ran = policy.execution == Execution::kThreads
              ? run_in_threads(sweep, todo, jobs, joints, runner, progress, journal.get())
              : run_in_processes(sweep, todo, jobs, joints, runner, progress, journal.get(), policy.crash_retries);
  }
  const int resumed = static_cast<int>(done.size());
  for (Run& r : ran) done.emplace(r.index, std::move(r));
  std::vector<Run> runs;  // in the shard's canonical order, however the runs ended
  for (const RunSpec& spec : mine) runs.push_back(std::move(done.at(spec.index)));
  Results results = summarize(std::move(runs), joints, policy.trace_dir);
  results.resumed_runs = resumed;
  results.truncated_rows = truncated;
  return results;
}

}  // namespace quatasc::study
