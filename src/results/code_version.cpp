#include "results/code_version.h"

#include "vigo_code_version.h"  // generated at build time

namespace vigo {

std::string codeVersion() { return VIGO_CODE_VERSION; }

}  // namespace vigo
