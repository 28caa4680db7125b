#include <quatasc/study/sweep.hpp>

#include <quatasc/assembly/runner.hpp>
#include <quatasc/assembly/task_compiler.hpp>
#include <quatasc/controller/redundancy_registry.hpp>
#include <quatasc/solvers/registry/registry.hpp>
#include <quatasc/study/names.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <set>

namespace quatasc::study {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Known names (check_names), each once: a name twice would make two cells of one.
void check_list(const std::vector<std::string>& items, NameKind kind, const char* field) {
  check_names(items, kind, field);
  std::set<std::string> seen;
  for (const std::string& item : items)
    if (!seen.insert(kind == NameKind::kRepresentation ? lower(item) : item).second)
      throw FieldError(field, "'" + item + "' is listed twice");
}

// The backends that cannot run a redundancy criterion (no inequalities, so no hierarchy).
std::set<std::string> equalities_only(const std::vector<std::string>& solvers) {
  std::set<std::string> out;
  for (const auto& solver : solvers)
    if (!quatasc::solvers::make(solver)->capabilities().inequalities) out.insert(solver);
  return out;
}

}  // namespace

Sweep Sweep::standard() {
  Sweep s;
  s.task_file = assembly::default_task_file();
  s.solvers = quatasc::solvers::backend_names();
  s.resolutions = default_redundancy_resolutions();
  s.representations = assembly::standard_representations();
  return s;
}

void Sweep::validate() const {
  if (task_file.empty()) throw FieldError("task_file", "empty; give a task file (YAML)");
  check_list(solvers, NameKind::kSolver, "solvers");
  check_list(resolutions, NameKind::kRedundancy, "resolutions");
  check_list(representations, NameKind::kRepresentation, "representations");
  if (seeds < 1 || seeds > 100000) throw FieldError("seeds", "expected 1..100000, got " + std::to_string(seeds));
  if (first_seed > std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(seeds - 1))
    throw FieldError("first_seed", "the last seed " + std::to_string(first_seed) + " + " + std::to_string(seeds) +
                                       " - 1 exceeds 2^64 - 1");
  if (!(std::isfinite(uncertainty_scale) && uncertainty_scale >= 0))
    throw FieldError("uncertainty_scale", "expected a finite value >= 0");
  const std::set<std::string> no_criteria = equalities_only(solvers);
  const bool runnable = std::any_of(resolutions.begin(), resolutions.end(), [&](const std::string& r) {
    return !controller::has_criterion(r) || no_criteria.size() < solvers.size();
  });
  if (!runnable)
    throw FieldError("resolutions", "no runnable cell: a redundancy criterion needs a backend with inequalities (not " +
                                        comma_list(solvers) + ")");
}

std::vector<RunSpec> Sweep::grid() const {
  validate();
  const std::set<std::string> no_criteria = equalities_only(solvers);
  std::vector<RunSpec> grid;
  int index = 0;
  for (const auto& representation : representations)
    for (const auto& resolution : resolutions)
      for (const auto& solver : solvers) {
        if (controller::has_criterion(resolution) && no_criteria.count(solver) > 0) continue;
        for (int s = 0; s < seeds; ++s)
          grid.push_back(RunSpec{index++, solver, resolution, representation,
                                 first_seed + static_cast<std::uint64_t>(s), uncertainty_scale, ""});
      }
  return grid;
}

}  // namespace quatasc::study
