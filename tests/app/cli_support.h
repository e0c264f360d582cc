// What the command-line tests share: running a shell command line and reading its exit code
// and standard output, a scratch directory per test process, and a file's bytes.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace vigo::test {

inline const std::string kVigo = std::string(VIGO_BINARY_DIR) + "/src/app/vigo";

struct CmdResult {
  int code;         // the exit code, -1 if the command did not exit normally
  std::string out;  // what it wrote to standard output
};

// Runs `command_line` through the shell (standard input /dev/null).
inline CmdResult runCommand(const std::string& command_line) {
  FILE* p = popen((command_line + " </dev/null").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (p && fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = p ? pclose(p) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// A directory of the system's temporary directory named `prefix` and this process's id (per
// process: concurrent test runs never share files), created if needed.
inline std::string scratchDir(const std::string& prefix) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / (prefix + std::to_string(getpid()));
  std::filesystem::create_directories(d);
  return d.string();
}

inline std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace vigo::test
