#pragma once
/// \file
/// Extensions: a shared library of one's own QP backends, redundancy weightings, redundancy
/// criteria and output modes, loaded at run time into a program that has quatasc in it
/// (`quatasc-bench --extension PATH`, Python's `quatasc.load_extension(path)`, a program of
/// one's own) so that its names are found wherever quatasc takes names: task files, option
/// checks, help texts, the sweep's names and defaults, and every message
/// (`docs/extending.md#extensions`).
///
/// An extension is built with the CMake function quatasc_add_extension() against quatasc's
/// headers only: quatasc's functions (register_backend() and the rest) stay undefined in it and
/// are resolved, when it is loaded, in the program that loads it, so that it registers into
/// that program's registries. (quatasc's libraries are static: an extension linked against them
/// would hold a second copy of every registry; if its calls bind to that copy, it registers
/// nothing the program sees, and load_extension() refuses it, saying so.) One source file of it
/// names its registration function once:
///
///   void register_my_solver() { quatasc::solvers::register_backend({"my_qp", "...", factory}); }
///   QUATASC_EXTENSION(register_my_solver)
///
/// Configuration time only: load extensions at start-up, before runs or sweeps start (the
/// registries are not thread-safe). An extension, once it registered something, is never
/// unloaded (the registries hold its factories).

#include <quatasc/version.hpp>

#include <string>
#include <vector>

namespace quatasc::assembly {

/// What one extension added to the registries, by name, in registration order.
struct Extension {
  std::string path;                       ///< the file, as an absolute path
  std::vector<std::string> backends;      ///< added to solvers::backend_names()
  std::vector<std::string> weightings;    ///< added to controller::weighting_names()
  std::vector<std::string> criteria;      ///< added to controller::criterion_names()
  std::vector<std::string> output_modes;  ///< added to task::output_mode_names()
};

/// Loads the extension at `path` (dlopen) and runs its registration function. Loading the same
/// file again returns what it added the first time and registers nothing. Throws
/// std::runtime_error naming the file: not found; not loadable (the loader's message, e.g. an
/// undefined symbol when the program does not export quatasc's functions: `docs/extending.md#extensions`);
/// not an extension (no QUATASC_EXTENSION); built for another quatasc version; its registration
/// threw (the registry's message; what it registered before stays); or it registered nothing
/// (the sign of an extension linked against its own copy of quatasc's libraries).
Extension load_extension(const std::string& path);

/// The extensions loaded so far, in load order (e.g. to pass them on to the programs a Slurm
/// job array starts).
std::vector<Extension> loaded_extensions();

}  // namespace quatasc::assembly

/// Names an extension's registration function (`void f()`, which calls register_backend(),
/// register_weighting(), register_criterion() or register_output_mode()); one use per
/// extension, at namespace scope. It defines the two C entry points load_extension() looks for:
/// the quatasc version the extension was compiled against and the registration call.
#define QUATASC_EXTENSION(register_function)                                                           \
  extern "C" __attribute__((visibility("default"))) const char* quatasc_extension_version() noexcept { \
    return ::quatasc::kVersion;                                                                        \
  }                                                                                                    \
  extern "C" __attribute__((visibility("default"))) void quatasc_extension_register() { register_function(); }
