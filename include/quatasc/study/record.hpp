#pragma once
/// \file
/// A run, a cell or a paired comparison as compare.json shows it: an ordered list of named,
/// typed values. The JSON writer and the Python bindings both read these records, so the
/// dicts Python returns are compare.json's objects without a JSON text in between.

#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace quatasc::study {

struct Run;
struct Cell;
struct PairedComparison;

/// A number as the report shows it: `decimals` fixed decimals (a cell's median), or 9
/// significant digits (decimals < 0). A non-finite value has no number: JSON null.
struct Number {
  double value = 0.0;
  int decimals = -1;
};

/// The text of `n` in compare.json ("null" when not finite).
std::string json_text(const Number& n);
/// The value that text stands for (rounded as shown; NaN when not finite).
double shown(const Number& n);

/// One value of a record: null, a flag, an integer, a number, a text or an interval [lo, hi].
using Value =
    std::variant<std::monostate, bool, std::int64_t, std::uint64_t, Number, std::string, std::pair<Number, Number>>;

/// One named value.
struct Field {
  std::string key;
  Value value;
};
using Record = std::vector<Field>;

/// compare.json's object of a run (compare.csv's columns; a robot of `joints` joints).
Record run_record(const Run& run, int joints);
/// compare.json's object of a cell (its interval as one [lo, hi]).
Record cell_record(const Cell& cell);
/// compare.json's object of a paired comparison.
Record paired_record(const PairedComparison& paired);

/// The JSON text of a value.
std::string json_text(const Value& value);

}  // namespace quatasc::study
