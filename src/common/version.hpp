// What a binary is: dcflow's version, the git commit it was built from (and whether the tree had uncommitted
// changes), the build type and the compiler. Written into every snapshot (and summary.json) so that a result
// names the code that produced it.
#pragma once
#include <string>

namespace dcflow {

struct BuildInfo {
  std::string version;    // project(dcflow VERSION ...)
  std::string git_commit; // `git describe --always` at build time ("unknown" outside a git checkout)
  bool git_dirty;         // the tree had uncommitted changes when built
  std::string build_type; // CMAKE_BUILD_TYPE
  std::string compiler;   // compiler id and version
};

const BuildInfo &Build();

} // namespace dcflow
