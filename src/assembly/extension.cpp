#include <quatasc/assembly/extension.hpp>

#include <quatasc/controller/redundancy_registry.hpp>
#include <quatasc/controller/weighting_registry.hpp>
#include <quatasc/solvers/registry/registry.hpp>
#include <quatasc/task/output_modes.hpp>

#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <stdexcept>

namespace quatasc::assembly {

namespace {

namespace fs = std::filesystem;

std::mutex& loading() {
  static std::mutex m;
  return m;
}

std::vector<Extension>& loaded() {
  static std::vector<Extension> extensions;
  return extensions;
}

// Every registry's names, to tell what an extension added.
struct Names {
  std::vector<std::string> backends = solvers::backend_names();
  std::vector<std::string> weightings = controller::weighting_names();
  std::vector<std::string> criteria = controller::criterion_names();
  std::vector<std::string> output_modes = task::output_mode_names();
};

// The names of `after` past those of `before` (registries only append).
std::vector<std::string> added(const std::vector<std::string>& before, const std::vector<std::string>& after) {
  return std::vector<std::string>(after.begin() + static_cast<std::ptrdiff_t>(before.size()), after.end());
}

Extension difference(const std::string& path, const Names& before, const Names& after) {
  return {path, added(before.backends, after.backends), added(before.weightings, after.weightings),
          added(before.criteria, after.criteria), added(before.output_modes, after.output_modes)};
}

bool empty(const Extension& e) {
  return e.backends.empty() && e.weightings.empty() && e.criteria.empty() && e.output_modes.empty();
}

std::string list(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return "[" + out + "]";
}

std::string what_it_added(const Extension& e) {
  return "backends " + list(e.backends) + ", weightings " + list(e.weightings) + ", criteria " + list(e.criteria) +
         ", output modes " + list(e.output_modes);
}

// The registries live in whichever object holds this function: the program itself (whose
// symbols are global when it exports them), or a shared object such as the Python module, which
// Python opens with RTLD_LOCAL. Re-opening that object RTLD_GLOBAL puts its symbols where an
// extension opened after it finds them, so that its register_backend() & co. bind to the
// registries that the object's own code reads.
void make_registries_visible() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&solvers::backend_names), &info) == 0 || info.dli_fname == nullptr) return;
  // The main program is not re-openable by its path (NULL), and needs not be.
  dlopen(info.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_GLOBAL);
}

}  // namespace

Extension load_extension(const std::string& path) {
  const std::lock_guard<std::mutex> lock(loading());
  const std::string who = "extension " + path;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw std::runtime_error(who + ": no such file");
  const std::string absolute = fs::canonical(path, ec).string();
  if (ec) throw std::runtime_error(who + ": " + ec.message());
  for (const Extension& e : loaded())
    if (e.path == absolute) return e;

  make_registries_visible();
  void* handle = dlopen(absolute.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* error = dlerror();
    throw std::runtime_error(who + ": cannot be loaded: " + (error ? error : "dlopen failed") +
                             " (an undefined quatasc symbol means the program does not export quatasc's "
                             "functions: docs/extending.md#extensions)");
  }
  using VersionFunction = const char* (*)() noexcept;
  using RegisterFunction = void (*)();
  const auto version = reinterpret_cast<VersionFunction>(dlsym(handle, "quatasc_extension_version"));
  const auto register_all = reinterpret_cast<RegisterFunction>(dlsym(handle, "quatasc_extension_register"));
  if (version == nullptr || register_all == nullptr) {
    dlclose(handle);
    throw std::runtime_error(who + ": not a quatasc extension (no QUATASC_EXTENSION(...) in it)");
  }
  if (std::string(version()) != kVersion) {
    const std::string built_for = version();
    dlclose(handle);
    throw std::runtime_error(who + ": built against quatasc " + built_for + ", this program is quatasc " + kVersion +
                             "; rebuild the extension");
  }

  const Names before;
  try {
    register_all();
  } catch (const std::exception& e) {
    // What it registered before the error stays (the registries hold its factories): so does it.
    const Extension partial = difference(absolute, before, Names{});
    if (!empty(partial)) loaded().push_back(partial);
    throw std::runtime_error(
        who + ": registration failed: " + e.what() +
        (empty(partial) ? std::string() : " (registered before the error: " + what_it_added(partial) + ")"));
  }
  const Extension extension = difference(absolute, before, Names{});
  if (empty(extension)) {
    dlclose(handle);
    throw std::runtime_error(who +
                             ": registered nothing into this program's registries; an extension linked against "
                             "quatasc's (static) libraries registers into its own copy of them: build it with "
                             "quatasc_add_extension() (docs/extending.md#extensions)");
  }
  loaded().push_back(extension);
  return extension;
}

std::vector<Extension> loaded_extensions() {
  const std::lock_guard<std::mutex> lock(loading());
  return loaded();
}

}  // namespace quatasc::assembly
