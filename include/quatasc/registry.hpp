#pragma once
/// \file
/// The table behind each registry of names (solvers::backends(), controller::weightings(),
/// controller::criteria(), assembly::representations()): entries with a `name`, kept in
/// registration order, looked up at configuration time only. Header-only; no layer of its own.
///
/// Every registry exposes the same functions for its kind KIND (backend, weighting,
/// criterion, output_mode, representation), free functions of its layer's namespace:
///
///   KINDs()                  the entries, in registration order
///   KIND_names()             their names
///   KIND_names_for_help()    "a | b | c"
///   has_KIND(name)           whether one is registered
///   register_KIND(entry)     adds one (not for representations: quaternion + the 12 Euler sequences)
///   make(...) / make_KIND(name, ...) / parse_KIND(name): the instance or value; an unknown
///                            name throws "unknown KIND 'x'; valid KINDs are [a, b, c]"
/// (docs/extending.md has the table of what to add where).

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace quatasc {

/// `Entry` has a std::string member `name`.
template <class Entry>
class Registry {
 public:
  /// `what` names the kind in messages ("solver", "weighting", ...).
  Registry(std::string what, std::vector<Entry> built_in) : what_(std::move(what)), entries_(std::move(built_in)) {}

  const std::vector<Entry>& entries() const { return entries_; }

  /// Adds an entry. Throws std::invalid_argument for a name that is not [a-z0-9_]+ or is
  /// registered already (the caller checks what else its entries need).
  void add(Entry entry) {
    if (!valid_name(entry.name))
      throw std::invalid_argument("register " + what_ + ": name '" + entry.name + "' is not [a-z0-9_]+");
    if (find(entry.name) != nullptr)
      throw std::invalid_argument("register " + what_ + ": '" + entry.name + "' is registered already");
    entries_.push_back(std::move(entry));
  }

  /// The entry of that name, or nullptr.
  const Entry* find(const std::string& name) const {
    const auto it = std::find_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.name == name; });
    return it == entries_.end() ? nullptr : &*it;
  }

  /// The entry of that name; else std::invalid_argument
  /// "unknown <what> 'x'; valid <what>s are [a, b, c]".
  const Entry& at(const std::string& name) const {
    if (const Entry* e = find(name)) return *e;
    throw std::invalid_argument("unknown " + what_ + " '" + name + "'; valid " + what_ + "s are [" + joined(", ") +
                                "]");
  }

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const Entry& e : entries_) out.push_back(e.name);
    return out;
  }

  /// The names joined by `separator` ("a | b | c" for help texts, "a, b, c" for messages).
  std::string joined(const std::string& separator) const {
    std::string out;
    for (const Entry& e : entries_) out += (out.empty() ? "" : separator) + e.name;
    return out;
  }

  static bool valid_name(const std::string& name) {
    return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    });
  }

 private:
  std::string what_;
  std::vector<Entry> entries_;
};

}  // namespace quatasc
