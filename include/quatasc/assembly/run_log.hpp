#pragma once
/// \file
/// The per-sample log of a run (log.csv): storage preallocated at configuration so that
/// recording a sample does not allocate; written to CSV once at the end.

#include <Eigen/Core>

#include <string>
#include <vector>

namespace quatasc::assembly {

class RunLog {
 public:
  /// Columns by name (the first must be "t"), room for `max_rows` samples. Allocates.
  RunLog(std::vector<std::string> columns, int max_rows);
  /// Starts a new row (false, and the sample is not recorded, when the log is full).
  bool begin_row();
  /// Sets column `c` of the current row.
  void set(int c, double value) { data_(rows_ - 1, c) = value; }
  int column(const std::string& name) const;  ///< configuration time; throws if unknown
  int rows() const { return rows_; }
  const std::vector<std::string>& columns() const { return columns_; }
  double at(int row, int c) const { return data_(row, c); }
  /// Writes the CSV; column `text_column` (e.g. the state) is written as
  /// text_values[int(value)] instead of a number. Throws std::runtime_error naming the path.
  void write_csv(const std::string& path, int text_column, const std::vector<std::string>& text_values) const;

 private:
  std::vector<std::string> columns_;
  Eigen::MatrixXd data_;
  int rows_ = 0;
};

}  // namespace quatasc::assembly
