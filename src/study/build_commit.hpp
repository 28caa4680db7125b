#pragma once
// The git commit this library was built from, as Origin::commit gives it. Defined in a source
// that cmake/build_commit.cmake generates at every build (build/src/study_generated/).

namespace quatasc::study::detail {

/// `git rev-parse HEAD` of the source tree when the library was last built, with
/// "-dirty-XXXXXXXX" when tracked files differed from it; "unknown (not a git checkout)"
/// outside one, "unknown (git not found)" without git.
const char* build_commit();

}  // namespace quatasc::study::detail
