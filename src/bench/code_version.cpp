#include "bench/code_version.h"

namespace vigo {

std::string codeVersion() {
#ifdef VIGO_CODE_VERSION
  return VIGO_CODE_VERSION;
#else
  return "unknown";
#endif
}

}  // namespace vigo
