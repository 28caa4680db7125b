// Fuzz target: the .qp reader from a stream (parse_qp), then the conversion to a
// qp::Problem. Documented: parse_qp throws std::runtime_error whose message starts with
// the source name; nothing else may escape, and an accepted file has finite data.

#include "fuzz_target.hpp"

#include <quatasc/qp/qp_file.hpp>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

const char* const quatasc::fuzz::kTargetName = "qp_file";

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  quatasc::qp::QpFile file;
  try {
    file = quatasc::qp::parse_qp(in, "fuzz.qp");
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).rfind("fuzz.qp:", 0) != 0) std::abort();
    return 0;
  }
  if (!file.P.allFinite() || !file.q.allFinite() || !file.A.allFinite() || !std::isfinite(file.r)) std::abort();
  const quatasc::qp::Problem problem = quatasc::qp::to_problem(file);
  if (problem.dimensions().n != file.n()) std::abort();
  return 0;
}
