#include <quatasc/study/journal.hpp>

#include <quatasc/study/names.hpp>
#include <quatasc/study/table.hpp>

#include "study/text.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace quatasc::study {

namespace fs = std::filesystem;

RowJournal::RowJournal(const std::string& path, int joints) : path_(path), joints_(joints) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path + ": cannot open for appending (" + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(fd_, &st) == 0 && st.st_size == 0) write_all(csv_line(csv_header(joints_)));
}

RowJournal::~RowJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void RowJournal::write_all(const std::string& text) {
  // One write for the whole line: a kill cuts at most this line, never an earlier one.
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(path_ + ": write failed (" + std::strerror(errno) + ")");
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd_) != 0) throw std::runtime_error(path_ + ": fsync failed (" + std::strerror(errno) + ")");
}

void RowJournal::append(const Run& run) {
  const std::string line = csv_line(csv_row(run, joints_));
  const std::lock_guard<std::mutex> lock(mutex_);
  write_all(line);
}

JournalRows read_journal(const std::string& path, int joints) {
  JournalRows out;
  std::string text;
  {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw std::runtime_error(path + ": cannot open");
    std::stringstream buffer;
    buffer << f.rdbuf();
    text = buffer.str();
  }
  const std::size_t complete = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
  if (complete < text.size()) {
    // The last write was cut short: that run has no row and runs again.
    out.truncated = 1;
    fs::resize_file(path, complete);
  }
  if (complete == 0) return out;  // not even the header: nothing finished
  const Table table = read_csv(path);
  if (table.header != csv_header(joints))
    throw std::runtime_error(path + ":1: not the rows header of this sweep's robot (" + std::to_string(joints) +
                             " joints)");
  int file_joints = 0;
  try {
    out.runs = runs_of_table(table, &file_joints);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return out;
}

void write_sweep_file(const SweepFile& file, const std::string& path) {
  const Sweep& s = file.sweep;
  Table t;
  t.header = {"key", "value"};
  t.rows = {{"task_file", s.task_file},
            {"solvers", text::join(s.solvers, ",")},
            {"resolutions", text::join(s.resolutions, ",")},
            {"representations", text::join(s.representations, ",")},
            {"seeds", std::to_string(s.seeds)},
            {"first_seed", std::to_string(s.first_seed)},
            {"uncertainty_scale", text::exact_number_text(s.uncertainty_scale)},
            {"shard", std::to_string(file.shard_index) + "/" + std::to_string(file.shard_count)},
            {"commit", file.commit}};
  write_csv(t, path);
}

SweepFile read_sweep_file(const std::string& path) {
  const Table t = read_csv(path);
  std::map<std::string, std::string> kv;
  for (const auto& row : t.rows) kv[row.at(0)] = row.at(1);
  const auto get = [&](const char* key) -> const std::string& {
    const auto it = kv.find(key);
    if (it == kv.end()) throw std::runtime_error(path + ": no key '" + key + "'");
    return it->second;
  };
  SweepFile f;
  try {
    f.sweep.task_file = get("task_file");
    f.sweep.solvers = text::split(get("solvers"), ',');
    f.sweep.resolutions = text::split(get("resolutions"), ',');
    f.sweep.representations = text::split(get("representations"), ',');
    f.sweep.seeds = std::stoi(get("seeds"));
    f.sweep.first_seed = std::stoull(get("first_seed"));
    f.sweep.uncertainty_scale = std::stod(get("uncertainty_scale"));
    const std::string& shard = get("shard");
    const std::size_t slash = shard.find('/');
    if (slash == std::string::npos) throw std::invalid_argument("shard");
    f.shard_index = std::stoi(shard.substr(0, slash));
    f.shard_count = std::stoi(shard.substr(slash + 1));
    f.commit = get("commit");
  } catch (const std::logic_error& e) {  // std::stoi and friends
    throw std::runtime_error(path + ": malformed value (" + e.what() + ")");
  }
  return f;
}

std::string sweep_difference(const SweepFile& a, const SweepFile& b) {
  const auto differ = [](const char* key, const std::string& x, const std::string& y) {
    return x == y ? std::string() : std::string(key) + ": '" + x + "' vs '" + y + "'";
  };
  for (const std::string& d :
       {differ("task_file", a.sweep.task_file, b.sweep.task_file),
        differ("solvers", text::join(a.sweep.solvers, ","), text::join(b.sweep.solvers, ",")),
        differ("resolutions", text::join(a.sweep.resolutions, ","), text::join(b.sweep.resolutions, ",")),
        differ("representations", text::join(a.sweep.representations, ","), text::join(b.sweep.representations, ",")),
        differ("uncertainty_scale", text::exact_number_text(a.sweep.uncertainty_scale),
               text::exact_number_text(b.sweep.uncertainty_scale)),
        differ("commit", a.commit, b.commit)})
    if (!d.empty()) return d;
  return "";
}

}  // namespace quatasc::study
