#include "common/version.hpp"
#include "common/version_info.hpp"

namespace dcflow {

const BuildInfo &Build() {
  static const BuildInfo info{DCFLOW_VERSION, DCFLOW_GIT_COMMIT, DCFLOW_GIT_DIRTY != 0, DCFLOW_BUILD_TYPE,
                              DCFLOW_COMPILER};
  return info;
}

} // namespace dcflow
