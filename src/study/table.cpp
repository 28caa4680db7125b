#include <quatasc/study/table.hpp>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace quatasc::study {

std::size_t Table::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  throw std::runtime_error("table has no column '" + name + "'");
}

double Table::number(std::size_t row, const std::string& name) const {
  const std::string& text = at(row, name);
  if (text == "true") return 1.0;
  if (text == "false") return 0.0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') throw std::runtime_error("column '" + name + "': '" + text + "' is not a number");
  return v;
}

namespace {
std::string quote(const std::string& field) {
  if (field.find_first_of(",\"\n") == std::string::npos) return field;
  std::string out = "\"";
  for (const char c : field) out += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}
void write_row(std::ostream& o, const std::vector<std::string>& row) {
  for (std::size_t i = 0; i < row.size(); ++i) o << (i ? "," : "") << quote(row[i]);
  o << '\n';
}
}  // namespace

std::string csv_line(const std::vector<std::string>& row) {
  std::ostringstream o;
  write_row(o, row);
  return o.str();
}

void write_csv(const Table& table, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  write_row(f, table.header);
  for (const auto& row : table.rows) write_row(f, row);
  if (!f) throw std::runtime_error(path + ": write failed");
}

Table read_csv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open");
  std::stringstream buffer;
  buffer << f.rdbuf();
  const std::string text = buffer.str();
  Table table;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false;
  int line = 1, row_line = 1;
  auto end_row = [&]() {
    row.push_back(field);
    field.clear();
    if (table.header.empty()) {
      table.header = row;
    } else if (row.size() != table.header.size()) {
      throw std::runtime_error(path + ":" + std::to_string(row_line) + ": expected " +
                               std::to_string(table.header.size()) + " fields, got " + std::to_string(row.size()));
    } else {
      table.rows.push_back(row);
    }
    row.clear();
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"')
        quoted = false;
      else {
        if (c == '\n') ++line;
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(field);
      field.clear();
    } else if (c == '\n') {
      end_row();
      row_line = ++line;
    } else if (c != '\r') {
      field += c;
    }
  }
  if (quoted) throw std::runtime_error(path + ":" + std::to_string(row_line) + ": unterminated quoted field");
  if (!field.empty() || !row.empty()) end_row();
  if (table.header.empty()) throw std::runtime_error(path + ": empty file, expected a CSV header");
  return table;
}

}  // namespace quatasc::study
