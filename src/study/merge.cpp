// Merging sweeps: the runs joined, the shards checked against their sweep files (one sweep,
// no run twice, nothing missing), the traces copied and the report written.

#include <quatasc/study/merge.hpp>

#include <quatasc/study/journal.hpp>
#include <quatasc/study/report.hpp>

#include "study/text.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

namespace quatasc::study {

namespace fs = std::filesystem;

namespace {

std::string cell_and_seed(const std::string& solver, const std::string& resolution, const std::string& representation,
                          std::uint64_t seed) {
  return solver + " / " + resolution + " / " + representation + ", seed " + std::to_string(seed);
}

std::string identity(const Run& r) {
  return cell_and_seed(r.solver, r.resolution, r.representation, r.seed) + ", uncertainty scale " +
         text::stored_number_text(r.uncertainty_scale);
}

std::string file_in(const std::string& dir, const char* name) { return (fs::path(dir) / name).string(); }

}  // namespace

std::vector<Run> merge_runs(const std::vector<std::vector<Run>>& sweeps) {
  if (sweeps.empty()) throw std::invalid_argument("merge: no shard given");
  // The report's cells are solver × resolution × representation: sweeps at different
  // uncertainty scales are different experiments, not shards of one.
  std::set<std::string> scales;
  for (const auto& sweep : sweeps)
    for (const Run& r : sweep) scales.insert(text::stored_number_text(r.uncertainty_scale));
  if (scales.size() > 1)
    throw std::runtime_error("merge: the sweeps have different uncertainty scales (" + *scales.begin() + " and " +
                             *std::next(scales.begin()) + "); merge sweeps of one scale");
  std::set<int> indices;
  std::set<std::string> seen;
  bool one_sweep = true;  // every run index once: shards of one sweep
  std::vector<Run> merged;
  for (const auto& sweep : sweeps)
    for (const Run& r : sweep) {
      const std::string id = identity(r);
      if (!seen.insert(id).second) throw std::runtime_error("merge: " + id + " appears twice");
      one_sweep &= indices.insert(r.index).second;
      merged.push_back(r);
    }
  if (one_sweep) {
    std::stable_sort(merged.begin(), merged.end(), [](const Run& a, const Run& b) { return a.index < b.index; });
  } else {
    // Sweeps of other seeds (e.g. first seeds 1001 and 1101): joined in the order given,
    // renumbered so that every run keeps a distinct index.
    for (std::size_t i = 0; i < merged.size(); ++i) merged[i].index = static_cast<int>(i);
  }
  return merged;
}

namespace {

// Refuses shards of different sweeps (task, axes, scale, commit in their sweep.csv) and
// shards that hold the same run twice, naming both folders' files. Returns the folders'
// sweep files (none when no folder has one).
std::vector<SweepFile> check_shards(const std::vector<std::string>& dirs, const std::vector<std::vector<Run>>& sweeps) {
  std::vector<std::string> with_file, without_file;
  for (const auto& dir : dirs) (fs::exists(file_in(dir, "sweep.csv")) ? with_file : without_file).push_back(dir);
  if (!with_file.empty() && !without_file.empty())
    throw std::runtime_error("merge: " + file_in(without_file.front(), "sweep.csv") + " is missing (" +
                             file_in(with_file.front(), "sweep.csv") +
                             " is there): these folders are not shards of one sweep");
  std::vector<SweepFile> files;
  if (without_file.empty()) {
    for (const auto& dir : dirs) files.push_back(read_sweep_file(file_in(dir, "sweep.csv")));
    for (std::size_t i = 1; i < dirs.size(); ++i) {
      const std::string difference = sweep_difference(files.front(), files[i]);
      if (!difference.empty())
        throw std::runtime_error("merge: " + file_in(dirs.front(), "sweep.csv") + " and " +
                                 file_in(dirs[i], "sweep.csv") + " are of different sweeps (" + difference + ")");
    }
  }
  std::map<std::string, std::size_t> holder;  // run identity -> the folder that holds it
  for (std::size_t i = 0; i < sweeps.size(); ++i)
    for (const Run& r : sweeps[i]) {
      const auto [it, fresh] = holder.emplace(identity(r), i);
      if (!fresh)
        throw std::runtime_error("merge: " + file_in(dirs[it->second], "compare.csv") + " and " +
                                 file_in(dirs[i], "compare.csv") + " overlap: both hold " + identity(r));
    }
  return files;
}

// The runs of `file`'s sweep (its grid), each with its shard; an error names the file.
std::vector<RunSpec> grid_of(const SweepFile& file, const std::string& path) {
  try {
    return file.sweep.grid();
  } catch (const std::exception& e) {
    throw std::runtime_error("merge: " + path + ": the runs of its sweep cannot be listed (" + e.what() + ")");
  }
}

std::string shard_text(int index, int count) { return std::to_string(index) + "/" + std::to_string(count); }

std::string runs_text(std::size_t n) { return std::to_string(n) + (n == 1 ? " run" : " runs"); }

// What the given shards lack of the sweeps their sweep files describe, "" for nothing: each
// sweep (first seed, seeds, shard count) must have every shard I/N, and each compare.csv
// every run of its shard. A row that is no run of its shard is an error.
std::string missing_runs(const std::vector<std::string>& dirs, const std::vector<SweepFile>& files,
                         const std::vector<std::vector<Run>>& sweeps) {
  constexpr std::size_t kListedRuns = 10;                 // a shard short of many runs keeps a readable message
  using SweepKey = std::tuple<std::uint64_t, int, int>;   // first seed, seeds, shard count
  std::map<SweepKey, std::map<int, std::size_t>> shards;  // -> shard index -> folder
  for (std::size_t i = 0; i < files.size(); ++i)
    shards[{files[i].sweep.first_seed, files[i].sweep.seeds, files[i].shard_count}][files[i].shard_index] = i;
  std::vector<std::string> missing;
  for (const auto& [key, given] : shards) {
    const SweepFile& first = files[given.begin()->second];
    const std::vector<RunSpec> grid = grid_of(first, file_in(dirs[given.begin()->second], "sweep.csv"));
    const int count = std::get<2>(key);
    const std::string seeds =
        std::to_string(first.sweep.first_seed) + "-" +
        std::to_string(first.sweep.first_seed + static_cast<std::uint64_t>(first.sweep.seeds) - 1);
    for (int shard = 0; shard < count; ++shard) {
      std::vector<const RunSpec*> specs;
      for (const RunSpec& spec : grid)
        if (spec.index % count == shard) specs.push_back(&spec);
      const auto it = given.find(shard);
      if (it == given.end()) {
        missing.push_back("shard " + shard_text(shard, count) + " of seeds " + seeds + " (" + runs_text(specs.size()) +
                          ") is not given");
        continue;
      }
      const std::string rows_path = file_in(dirs[it->second], "compare.csv");
      std::map<int, const RunSpec*> by_index;
      for (const RunSpec* spec : specs) by_index[spec->index] = spec;
      for (const Run& r : sweeps[it->second]) {
        const auto spec = by_index.find(r.index);
        if (spec == by_index.end() || spec->second->solver != r.solver || spec->second->resolution != r.resolution ||
            spec->second->representation != r.representation || spec->second->seed != r.seed)
          throw std::runtime_error("merge: " + rows_path + ": run " + std::to_string(r.index) + " (" +
                                   cell_and_seed(r.solver, r.resolution, r.representation, r.seed) +
                                   ") is not a run of shard " + shard_text(shard, count) + " of " +
                                   file_in(dirs[it->second], "sweep.csv"));
        by_index.erase(spec);
      }
      if (by_index.empty()) continue;
      std::string lacking;
      std::size_t listed = 0;
      for (const auto& [index, spec] : by_index) {
        if (listed++ == kListedRuns) {
          lacking += "; ...";
          break;
        }
        lacking += (lacking.empty() ? "" : "; ") +
                   cell_and_seed(spec->solver, spec->resolution, spec->representation, spec->seed);
      }
      missing.push_back(rows_path + " holds " + std::to_string(specs.size() - by_index.size()) + " of shard " +
                        shard_text(shard, count) + "'s " + runs_text(specs.size()) + ", without " + lacking);
    }
  }
  return text::join(missing, "; ");
}

}  // namespace

Results merge_directories(const std::vector<std::string>& dirs, const std::string& out_dir,
                          const MergeOptions& options) {
  std::vector<std::vector<Run>> sweeps;
  int joints = -1;
  for (const auto& dir : dirs) {
    const std::string path = file_in(dir, "compare.csv");
    if (!fs::exists(path) && fs::exists(file_in(dir, "rows.csv")))
      throw std::runtime_error("merge: " + path + " is missing: the sweep in " + dir +
                               " did not finish (finish it with `quatasc-bench compare --resume " + dir + "`)");
    int j = 0;
    try {
      sweeps.push_back(runs_of_table(read_csv(path), &j));
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      throw std::runtime_error(what.rfind(path, 0) == 0 ? what : path + ": " + what);
    }
    if (joints >= 0 && j != joints) throw std::runtime_error("merge: shards have different columns");
    joints = j;
  }
  const std::vector<SweepFile> files = check_shards(dirs, sweeps);
  const std::string missing = missing_runs(dirs, files, sweeps);
  if (!missing.empty() && !options.allow_partial)
    throw std::runtime_error("merge: the shards are not the whole sweep: " + missing +
                             " (merge with --allow-partial, MergeOptions::allow_partial, to report what there is)");
  Results merged = summarize(merge_runs(sweeps), std::max(joints, 0));
  merged.missing = missing;
  fs::create_directories(out_dir);
  for (const auto& dir : dirs) {
    const fs::path traces = fs::path(dir) / "traces";
    if (fs::exists(traces) && fs::weakly_canonical(traces) != fs::weakly_canonical(fs::path(out_dir) / "traces"))
      fs::copy(traces, fs::path(out_dir) / "traces",
               fs::copy_options::recursive | fs::copy_options::skip_existing);  // the first shard's trace stays
  }
  write_report(merged, out_dir);
  return merged;
}

}  // namespace quatasc::study
