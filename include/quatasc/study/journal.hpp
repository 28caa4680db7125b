#pragma once
/// \file
/// Sweeps that survive being killed: the rows file, where each run's compare.csv row is
/// appended and flushed to disk as soon as the run ends, and the sweep file, which names
/// the sweep, shard and commit those rows belong to. `quatasc-bench compare --resume DIR`
/// reads both and reruns only the (cell, seed) pairs that have no row; `merge` reads the
/// sweep files to refuse shards of different sweeps.

#include <quatasc/study/results.hpp>
#include <quatasc/study/sweep.hpp>

#include <mutex>
#include <string>
#include <vector>

namespace quatasc::study {

/// The rows file of a sweep in progress: compare.csv's header, then one row per finished
/// run in the order the runs end. Each append is one write(2) followed by fsync(2), so a
/// kill leaves every finished run's row on disk and at most the last row cut short.
class RowJournal {
 public:
  /// Opens `path` for appending (created with the header of a `joints`-joint robot when
  /// absent or empty). Throws std::runtime_error naming the path.
  RowJournal(const std::string& path, int joints);
  ~RowJournal();
  RowJournal(const RowJournal&) = delete;
  RowJournal& operator=(const RowJournal&) = delete;
  /// Appends the row of `run` and flushes it to disk; thread-safe. Throws
  /// std::runtime_error naming the path when the write fails.
  void append(const Run& run);

 private:
  void write_all(const std::string& text);
  std::string path_;
  int joints_;
  int fd_ = -1;
  std::mutex mutex_;
};

/// What an earlier sweep's rows file holds.
struct JournalRows {
  std::vector<Run> runs;  ///< its complete rows, in file order
  int truncated = 0;      ///< 1 when its last row was cut short (and is dropped), else 0
};

/// Reads a rows file. A last line without its newline (a write cut short by a kill) is
/// dropped, and the file is cut back to its last complete row so that appends continue
/// from there. Throws std::runtime_error "path:line: ..." for any other malformed line, or
/// a header not that of a `joints`-joint robot.
JournalRows read_journal(const std::string& path, int joints);

/// A sweep folder's identity: DIR/sweep.csv (key,value rows).
struct SweepFile {
  Sweep sweep;
  int shard_index = 0, shard_count = 1;
  std::string commit;  ///< the commit of the build that ran it (Origin::commit)
};

/// Writes `file` to `path`; throws std::runtime_error naming the path.
void write_sweep_file(const SweepFile& file, const std::string& path);
/// Reads a file write_sweep_file() wrote; throws std::runtime_error "path: ..." naming a
/// missing or malformed key.
SweepFile read_sweep_file(const std::string& path);

/// "" when `a` and `b` are the same sweep (task, axes, uncertainty scale and commit; the
/// seeds and shard may differ), else the first difference, e.g. "solvers: 'pinv' vs 'ipopt'".
std::string sweep_difference(const SweepFile& a, const SweepFile& b);

}  // namespace quatasc::study
