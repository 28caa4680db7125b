#include <quatasc/study/names.hpp>

#include <quatasc/assembly/task_compiler.hpp>
#include <quatasc/controller/redundancy_registry.hpp>
#include <quatasc/controller/weighting_registry.hpp>
#include <quatasc/solvers/registry/registry.hpp>

#include "study/text.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace quatasc::study {

std::vector<std::string> valid_names(NameKind kind) {
  switch (kind) {
    case NameKind::kSolver: return solvers::backend_names();
    case NameKind::kWeighting: return controller::weighting_names();
    case NameKind::kRedundancy: {
      std::vector<std::string> names = controller::weighting_names();
      for (const std::string& c : controller::criterion_names()) names.push_back(c);
      return names;
    }
    case NameKind::kRepresentation: {
      std::vector<std::string> names;
      for (const assembly::RepresentationEntry& e : assembly::representations()) names.push_back(e.name);
      return names;
    }
  }
  return {};
}

void check_names(const std::vector<std::string>& items, NameKind kind, const std::string& field) {
  if (items.empty()) throw FieldError(field, "empty list");
  const std::vector<std::string> valid = valid_names(kind);
  for (const std::string& item : items) {
    std::string key = item;
    if (kind == NameKind::kRepresentation)
      for (char& c : key) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (std::find(valid.begin(), valid.end(), key) == valid.end()) {
      std::string list;
      for (const auto& v : valid) list += (list.empty() ? "" : ", ") + v;
      throw FieldError(field, "unknown value '" + item + "'; valid values are [" + list + "]");
    }
  }
}

std::string names_help(NameKind kind, const std::string& what) {
  switch (kind) {
    case NameKind::kSolver: return what + ": " + solvers::backend_names_for_help();
    case NameKind::kWeighting: return what + ": " + controller::weighting_names_for_help();
    case NameKind::kRedundancy:
      return what + ": " + controller::weighting_names_for_help() + " | " + controller::criterion_names_for_help() +
             " (a criterion runs with the task file's M)";
    case NameKind::kRepresentation: return what + ": " + assembly::representation_names_for_help();
  }
  return what;
}

std::vector<std::string> default_redundancy_resolutions() {
  std::vector<std::string> names = controller::weighting_names();
  for (const std::string& c : controller::criterion_names())
    if (c != "kinetic_energy") names.push_back(c);
  return names;
}

std::string comma_list(const std::vector<std::string>& names) { return text::join(names, ","); }

}  // namespace quatasc::study
