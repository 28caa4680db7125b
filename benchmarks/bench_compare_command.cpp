// quatasc-bench compare (a sweep here, resumed, or as a Slurm job array) and merge.

#include "bench_compare_command.hpp"

#include "bench_options.hpp"
#include "bench_slurm.hpp"

#include <quatasc/study/study.hpp>
#include <quatasc/study/task_values.hpp>

#include <boost/program_options.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>
#include <thread>

namespace quatasc::programs {

namespace fs = std::filesystem;
namespace po = boost::program_options;
using study::comma_list;
using study::NameKind;
using study::names_help;

namespace {

// A Sweep or RunPolicy field's error as the option that set it (the checks are the
// library's, written once in Sweep::validate() and RunPolicy::validate()).
[[noreturn]] void rethrow_as_option(const study::FieldError& e) {
  static const std::map<std::string, std::string> kOption{{"task_file", "--task"},
                                                          {"solvers", "--solvers"},
                                                          {"resolutions", "--weightings"},
                                                          {"representations", "--representations"},
                                                          {"seeds", "--seeds"},
                                                          {"first_seed", "--first-seed"},
                                                          {"uncertainty_scale", "--uncertainty-scale"},
                                                          {"jobs", "--jobs"},
                                                          {"shard", "--shard"},
                                                          {"crash_retries", "--crash-retries"}};
  const auto it = kOption.find(e.field());
  throw std::invalid_argument((it == kOption.end() ? e.field() : it->second) + ": " + e.detail());
}

// The whole command line, for compare.json's origin.
std::string command_line_of(int argc, char** argv) {
  std::string out = "quatasc-bench";
  for (int i = 0; i < argc; ++i) out += std::string(" ") + argv[i];
  return out;
}

// The first sweep option given with --resume whose value is not the resumed sweep's, as
// "--seeds 5 is not DIR/sweep.csv's seeds 3", or "" when every option given agrees (the
// command of the sweep with --resume added stays valid).
std::string resume_difference(const study::SweepFile& file, const std::string& path, const po::variables_map& vm,
                              const study::Sweep& given, const study::RunPolicy& given_policy) {
  const auto same_file = [](const std::string& a, const std::string& b) {
    std::error_code ec_a, ec_b;
    const fs::path ca = fs::weakly_canonical(a, ec_a), cb = fs::weakly_canonical(b, ec_b);
    return a == b || (!ec_a && !ec_b && ca == cb);
  };
  struct Option {
    const char* name;
    const char* field;  // sweep.csv's key
    std::string value, resumed;
    bool same;
  };
  const std::string shard = std::to_string(given_policy.shard_index) + "/" + std::to_string(given_policy.shard_count);
  const std::string resumed_shard = std::to_string(file.shard_index) + "/" + std::to_string(file.shard_count);
  const std::vector<Option> options{
      {"task", "task_file", given.task_file, file.sweep.task_file, same_file(given.task_file, file.sweep.task_file)},
      {"solvers", "solvers", comma_list(given.solvers), comma_list(file.sweep.solvers),
       given.solvers == file.sweep.solvers},
      {"weightings", "resolutions", comma_list(given.resolutions), comma_list(file.sweep.resolutions),
       given.resolutions == file.sweep.resolutions},
      {"representations", "representations", comma_list(given.representations), comma_list(file.sweep.representations),
       given.representations == file.sweep.representations},
      {"seeds", "seeds", std::to_string(given.seeds), std::to_string(file.sweep.seeds),
       given.seeds == file.sweep.seeds},
      {"first-seed", "first_seed", std::to_string(given.first_seed), std::to_string(file.sweep.first_seed),
       given.first_seed == file.sweep.first_seed},
      {"uncertainty-scale", "uncertainty_scale", study::shortest_decimal(given.uncertainty_scale),
       study::shortest_decimal(file.sweep.uncertainty_scale), given.uncertainty_scale == file.sweep.uncertainty_scale},
      {"shard", "shard", shard, resumed_shard, shard == resumed_shard}};
  for (const Option& o : options)
    if (vm.count(o.name) && !vm[o.name].defaulted() && !o.same)
      return std::string("--") + o.name + " " + o.value + " is not " + path + "'s " + o.field + " " + o.resumed;
  return "";
}

// --resume DIR: the sweep and shard are DIR/sweep.csv's, run by this build's commit. A sweep
// option may be given too (the sweep's own command with --resume added), but only with the
// value sweep.csv holds.
void resume_from(const std::string& dir, const po::variables_map& vm, study::Sweep& sweep, study::RunPolicy& policy,
                 std::string& out_dir) {
  if (vm.count("slurm"))
    throw std::invalid_argument("--resume: the sweep is " + dir + "/sweep.csv's; not with --slurm");
  const std::string path = (fs::path(dir) / "sweep.csv").string();
  if (!fs::exists(path))
    throw std::invalid_argument("--resume " + dir + ": " + path + " is missing (not a compare folder)");
  const study::SweepFile file = study::read_sweep_file(path);
  const std::string difference = resume_difference(file, path, vm, sweep, policy);
  if (!difference.empty())
    throw std::invalid_argument("--resume " + dir + ": " + difference +
                                "; a resumed sweep is the one its sweep.csv names (give no sweep option, or its own)");
  if (vm.count("out") && !vm["out"].defaulted()) {
    std::error_code ec;
    if (fs::weakly_canonical(out_dir, ec) != fs::weakly_canonical(dir, ec))
      throw std::invalid_argument("--resume " + dir + ": --out " + out_dir +
                                  " is another folder; a resumed sweep "
                                  "writes into its own folder");
  }
  const std::string commit = study::Origin::here().commit;
  if (file.commit != commit)
    throw std::invalid_argument("--resume " + dir + ": its runs are of commit " + file.commit + ", this build is " +
                                commit + "; resume with that build, or start the sweep again");
  sweep = file.sweep;
  policy.shard_index = file.shard_index;
  policy.shard_count = file.shard_count;
  out_dir = dir;
  policy.resume = true;
}

// The side-by-side replay of the sweep's most different pair, and its section at the end of
// compare.md (docs/replay.md#replay-compare).
void write_most_different_pair(const study::Sweep& sweep, const study::Results& results, const std::string& out_dir) {
  const std::optional<study::RunPair> pair = study::most_different_pair(results.runs);
  if (!pair) return;  // no draw run by two cells
  const study::PairReplay replay = study::write_pair_replay(sweep, *pair, out_dir);
  const std::string md = (fs::path(out_dir) / "compare.md").string();
  std::ofstream f(md, std::ios::app);
  f << "\n" << study::pair_replay_markdown(replay, out_dir);
  if (!f.flush()) throw std::runtime_error(md + ": write failed");
  const auto cell = [](const study::Run& r) { return r.solver + " / " + r.resolution + " / " + r.representation; };
  const char* kind = pair->outcomes_differ ? "one inserted, one failed"
                     : pair->a.success     ? "both inserted"
                                           : "both failed";
  std::printf("  most different pair: %s vs %s, seed %llu (%s; cycle times %.2f s apart)", cell(pair->a).c_str(),
              cell(pair->b).c_str(), static_cast<unsigned long long>(pair->a.seed), kind,
              pair->cycle_time_difference_s);
  if (!replay.page.empty()) std::printf(" -> %s", replay.page.c_str());
  std::printf("%s%s\n", replay.note.empty() ? "" : "; ", replay.note.c_str());
}

}  // namespace

int command_compare(int argc, char** argv) {
  study::Sweep sweep = study::Sweep::standard();
  // Child processes: a crashing run is that run's failure, not the sweep's.
  study::RunPolicy policy;
  policy.execution = study::Execution::kProcesses;
  policy.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string solvers = comma_list(sweep.solvers), weightings = comma_list(sweep.resolutions),
              representations = comma_list(sweep.representations), shard = "0/1", first_seed = "1", scale = "1",
              out_dir = "results/compare", resume;
  SlurmOptions slurm;
  po::options_description desc("quatasc-bench compare: sweep solvers x weightings x representations x seeds");
  desc.add_options()("help,h", "this help")("version", "print the program's name and quatasc's version, and exit")(
      "task", po::value(&sweep.task_file)->default_value(sweep.task_file), "task file (YAML)")(
      "solvers", po::value(&solvers)->default_value(solvers),
      names_help(NameKind::kSolver, "comma-separated QP backends").c_str())(
      "weightings", po::value(&weightings)->default_value(weightings),
      names_help(NameKind::kRedundancy, "comma-separated redundancy resolutions").c_str())(
      "representations", po::value(&representations)->default_value(representations),
      names_help(NameKind::kRepresentation, "comma-separated orientation representations").c_str())(
      "seeds", po::value(&sweep.seeds)->default_value(sweep.seeds), "uncertainty draws per cell (seeds S..S+N-1)")(
      "first-seed", po::value(&first_seed)->default_value(first_seed),
      "S: the first seed of the draws (each reruns alone with `run --seed N --draw-uncertainty`)")(
      "uncertainty-scale", po::value(&scale)->default_value(scale),
      "K >= 0: multiply every drawn range by K (0: the nominal scene)")(
      "jobs,j", po::value(&policy.jobs)->default_value(policy.jobs), "concurrent runs")(
      "shard", po::value(&shard)->default_value(shard), "run only shard I of N (I/N, 0-based)")(
      "out", po::value(&out_dir)->default_value(out_dir), "output folder")(
      "resume", po::value(&resume),
      "DIR: finish the interrupted sweep in DIR (its sweep.csv), rerunning only the runs without a row in "
      "DIR/rows.csv")("crash-retries", po::value(&policy.crash_retries)->default_value(policy.crash_retries),
                      "runs again a run whose process crashed this many times, then records it as a crash")(
      "slurm", "submit the sweep as a Slurm job array (sbatch), one task per shard, instead of running it")(
      "shards", po::value(&slurm.shards)->default_value(slurm.shards), "--slurm: array tasks, one shard each")(
      "partition", po::value(&slurm.partition), "--slurm: the partition (default: the cluster's)")(
      "time", po::value(&slurm.time)->default_value(slurm.time), "--slurm: each task's time limit ([D-]HH:MM:SS)")(
      "cpus-per-task", po::value(&slurm.cpus_per_task)->default_value(slurm.cpus_per_task),
      "--slurm: CPUs of each task, its shard's --jobs")(
      "max-running", po::value(&slurm.max_running)->default_value(slurm.max_running),
      "--slurm: at most M tasks at once (--array=0-N%M); 0: no limit")(
      "dry-run", "--slurm: print the sbatch script, submit nothing")(
      "wait", "--slurm: wait for the array to end, then merge its shards into --out")(
      "no-replay",
      "write no side-by-side replay of the most different pair (OUT/most_different/replay.html; it runs that "
      "pair's two runs again with their logs)")("quiet,q", "no progress line");
  po::variables_map vm;
  po::store(po::command_line_parser(argc, argv).options(desc).run(), vm);
  if (vm.count("help")) {
    std::cout << desc;
    return 0;
  }
  po::notify(vm);
  sweep.solvers = split(solvers, ',');
  sweep.resolutions = split(weightings, ',');
  sweep.representations = split(representations, ',');
  sweep.first_seed = parse_seed(first_seed, "--first-seed");
  sweep.uncertainty_scale = parse_number(scale, "--uncertainty-scale");
  const auto parts = split(shard, '/');
  if (parts.size() != 2) throw std::invalid_argument("--shard: expected I/N, got '" + shard + "'");
  policy.shard_index = static_cast<int>(parse_number(parts[0], "--shard"));
  policy.shard_count = static_cast<int>(parse_number(parts[1], "--shard"));
  if (policy.jobs == 0) throw std::invalid_argument("--jobs: expected 1..1024, got 0");
  policy.progress = !vm.count("quiet");
  const bool on_slurm = vm.count("slurm") > 0;
  slurm.dry_run = vm.count("dry-run") > 0;
  slurm.wait = vm.count("wait") > 0;
  if (!on_slurm)
    for (const char* option : {"shards", "partition", "time", "cpus-per-task", "max-running", "dry-run", "wait"})
      if (vm.count(option) && !vm[option].defaulted())
        throw std::invalid_argument(std::string("--") + option + ": only with --slurm");
  if (on_slurm && !vm["shard"].defaulted())
    throw std::invalid_argument("--shard: not with --slurm (each array task runs one shard of --shards)");
  if (!resume.empty()) resume_from(resume, vm, sweep, policy, out_dir);
  policy.trace_dir = (fs::path(out_dir) / "traces").string();
  policy.rows_file = (fs::path(out_dir) / "rows.csv").string();
  try {
    sweep.validate();
    policy.validate();
  } catch (const study::FieldError& e) {
    rethrow_as_option(e);
  }
  const std::string command_line = command_line_of(argc, argv);
  if (on_slurm) return run_on_slurm(sweep, slurm, out_dir, command_line);
  if (!policy.resume) {
    // A fresh sweep: its identity first, then the rows as the runs end.
    fs::create_directories(out_dir);
    fs::remove(policy.rows_file);
    study::write_sweep_file({sweep, policy.shard_index, policy.shard_count, study::Origin::here().commit},
                            (fs::path(out_dir) / "sweep.csv").string());
  }
  const auto t0 = std::chrono::steady_clock::now();
  study::Results results = study::run(sweep, policy);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  results.origin.command_line = command_line;
  study::write_report(results, out_dir);
  std::printf("compare: %zu runs in %zu cells -> %s/{compare.csv, compare.md, compare.json, *.png}\n",
              results.runs.size(), results.cells.size(), out_dir.c_str());
  if (policy.resume)
    std::printf("  resumed: %d runs from rows.csv%s, %zu run now\n", results.resumed_runs,
                results.truncated_rows ? " (its last row was cut short: rerun)" : "",
                results.runs.size() - static_cast<std::size_t>(results.resumed_runs));
  std::printf("  wall time of the runs %.1f s (%d job%s)\n", wall_s, policy.jobs, policy.jobs == 1 ? "" : "s");
  if (!vm.count("no-replay")) write_most_different_pair(sweep, results, out_dir);
  std::fputs(study::console_table(results).c_str(), stdout);
  const std::string note = study::demonstration_note(results);
  if (!note.empty()) std::printf("%s\n", note.c_str());
  return 0;
}

int command_merge(int argc, char** argv) {
  std::vector<std::string> dirs;
  std::string out;
  po::options_description desc("quatasc-bench merge DIR... --out DIR: join compare shards");
  desc.add_options()("help,h", "this help")("version", "print the program's name and quatasc's version, and exit")(
      "out", po::value(&out)->required(), "output folder")("dirs", po::value(&dirs)->multitoken(),
                                                           "shard output folders")(
      "allow-partial",
      "merge shards that are not the whole sweep (a shard missing, a shard short of runs): warn, and say so in "
      "compare.md and compare.json, instead of refusing");
  po::positional_options_description pos;
  pos.add("dirs", -1);
  po::variables_map vm;
  po::store(po::command_line_parser(argc, argv).options(desc).positional(pos).run(), vm);
  if (vm.count("help")) {
    std::cout << desc;
    return 0;
  }
  po::notify(vm);
  if (dirs.empty()) throw std::invalid_argument("merge: give at least one shard folder");
  study::MergeOptions options;
  options.allow_partial = vm.count("allow-partial") > 0;
  study::Results merged = study::merge_directories(dirs, out, options);
  merged.origin.command_line = command_line_of(argc, argv);
  study::write_report(merged, out);
  if (!merged.missing.empty())
    std::fprintf(stderr, "merge: warning: a partial merge, not the whole sweep: %s\n", merged.missing.c_str());
  std::printf("merge: %zu shards -> %s/compare.csv%s\n", dirs.size(), out.c_str(),
              merged.missing.empty() ? "" : " (partial)");
  return 0;
}

}  // namespace quatasc::programs
