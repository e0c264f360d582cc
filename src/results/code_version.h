// The code version recorded with every experiment (project version + git commit at configure
// time). Databases from different code versions are never merged silently.
#pragma once

#include <string>

namespace vigo {
std::string codeVersion();
}
