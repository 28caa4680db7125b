#include <quatasc/assembly/run_log.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace quatasc::assembly {

RunLog::RunLog(std::vector<std::string> columns, int max_rows)
    : columns_(std::move(columns)),
      data_(Eigen::MatrixXd::Zero(max_rows, static_cast<Eigen::Index>(columns_.size()))) {}

bool RunLog::begin_row() {
  if (rows_ >= data_.rows()) return false;
  ++rows_;
  return true;
}

int RunLog::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == name) return static_cast<int>(i);
  throw std::invalid_argument("run log has no column '" + name + "'");
}

void RunLog::write_csv(const std::string& path, int text_column, const std::vector<std::string>& text_values) const {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  for (std::size_t c = 0; c < columns_.size(); ++c) std::fprintf(f.get(), "%s%s", c ? "," : "", columns_[c].c_str());
  std::fputc('\n', f.get());
  for (int r = 0; r < rows_; ++r) {
    for (Eigen::Index c = 0; c < data_.cols(); ++c) {
      if (c) std::fputc(',', f.get());
      const double v = data_(r, c);
      if (c == text_column) {
        const auto k = static_cast<std::size_t>(v);
        std::fputs(k < text_values.size() ? text_values[k].c_str() : "?", f.get());
      } else if (std::isfinite(v)) {
        std::fprintf(f.get(), "%.9g", v);
      } else {
        std::fputs("nan", f.get());
      }
    }
    std::fputc('\n', f.get());
  }
  if (std::ferror(f.get())) throw std::runtime_error(path + ": write failed");
}

}  // namespace quatasc::assembly
