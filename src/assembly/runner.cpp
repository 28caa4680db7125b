#include <quatasc/assembly/runner.hpp>

#include <quatasc/assembly/assembly.hpp>
#include <quatasc/assembly/plots.hpp>
#include <quatasc/assembly/replay_page.hpp>
#include <quatasc/robot/data_directory.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace quatasc::assembly {

namespace fs = std::filesystem;

std::string default_task_file() {
  return (fs::path(robot::data_directory()) / "tasks" / "estop_insertion.yaml").string();
}

namespace {

// RunOptions::on_sample as an observer: the sample right before the plant gets its command.
class SampleCallback final : public StepObserver {
 public:
  explicit SampleCallback(const std::function<void(const StepRecord&)>& callback) : callback_(&callback) {}
  void commanded(const Assembly&, const StepRecord& r) noexcept override { (*callback_)(r); }

 private:
  const std::function<void(const StepRecord&)>* callback_;
};

// log.csv, replay.html, summary.json and the figures into RunOptions::out_dir, and the log to on_log.
void write_outputs(const RunOptions& o, const Assembly& assembly, const SampleLog& log, const RunSummary& summary) {
  std::vector<std::string> state_names;
  for (int s = 0; s < assembly.machine().state_count(); ++s) state_names.push_back(assembly.machine().state_name(s));
  if (o.write_log && o.on_log) o.on_log(log.log(), state_names);
  if (o.out_dir.empty()) return;
  fs::create_directories(o.out_dir);
  if (o.write_log) log.log().write_csv((fs::path(o.out_dir) / "log.csv").string(), log.state_column(), state_names);
  if (o.write_log) write_run_replay(assembly, o.out_dir);  // reads the log.csv just written
  write_summary_json(summary, (fs::path(o.out_dir) / "summary.json").string());
  if (o.write_log && o.write_plots) plot_run(o.out_dir, state_names);
}

// The one run of both overloads: `external` is a plant given by the caller (a robot over
// the network), or null for the Bullet scene the assembly builds.
RunSummary run_on_plant(const RunOptions& o, Plant* external) {
  Assembly assembly(o, external);
  SummaryMetrics metrics(assembly);
  SampleLog log(assembly, metrics, o.write_log && (!o.out_dir.empty() || o.on_log) ? assembly.max_samples() : 0);
  SampleCallback callback(o.on_sample);
  assembly.add_observer(metrics);
  assembly.add_observer(log);
  if (o.on_sample) assembly.add_observer(callback);
  while (assembly.step() == StepOutcome::kRunning) {}
  const RunSummary summary = assembly.finish();
  write_outputs(o, assembly, log, summary);
  return summary;
}

}  // namespace

RunSummary run_assembly(const RunOptions& options) { return run_on_plant(options, nullptr); }

RunSummary run_assembly(const RunOptions& options, Plant& plant) { return run_on_plant(options, &plant); }

}  // namespace quatasc::assembly
