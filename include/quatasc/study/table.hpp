#pragma once
/// \file
/// A small string table with CSV input/output (RFC 4180 quoting), the one format the
/// comparison's rows travel in: written by `compare`, read back by `merge`, so that both
/// produce their reports from the same rows.

#include <string>
#include <vector>

namespace quatasc::study {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  /// Index of a column; throws std::runtime_error naming it if absent.
  std::size_t column(const std::string& name) const;
  const std::string& at(std::size_t row, const std::string& name) const { return rows[row][column(name)]; }
  double number(std::size_t row, const std::string& name) const;
};

/// Writes `table` as CSV; throws std::runtime_error naming the path on failure.
void write_csv(const Table& table, const std::string& path);
/// One CSV line of `row` (quoted as write_csv quotes), with its newline.
std::string csv_line(const std::vector<std::string>& row);
/// Reads a CSV written by write_csv; throws std::runtime_error "path:line: ..." for a
/// malformed file (unbalanced quotes, a row whose field count differs from the header).
Table read_csv(const std::string& path);

}  // namespace quatasc::study
