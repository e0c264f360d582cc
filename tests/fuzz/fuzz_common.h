// Shared by the libFuzzer targets: a private scratch directory laid out like the repository
// (the shipped scenarios, test data and configs linked in, so that relative references
// resolve), writing the input to a file there, and the one rule of every target: the input is
// either accepted or refused with one of the project's bad-input errors (the exceptions the
// `vigo` command maps to exit code 2). Anything else propagates and is a finding: libFuzzer
// reports an uncaught exception as a crash.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/config.h"

namespace vigo::fuzz {

namespace fs = std::filesystem;

// work/                      (one per process, removed at exit)
//   configs -> VIGO_SOURCE_DIR/configs
//   s/  every file of scenarios/ and tests/data/ linked, the target's input written here
//   s/sweeps/  the same links again (sweeps name their suite as ../ci.yaml or tiny_suite.yaml)
inline void linkAll(const fs::path& from_dir, const fs::path& into) {
  for (const auto& e : fs::directory_iterator(from_dir)) {
    const fs::path link = into / e.path().filename();
    if (e.path().filename() == "sweeps" || fs::exists(fs::symlink_status(link))) continue;
    fs::create_symlink(e.path(), link);
  }
}

struct Workspace {
  fs::path root;
  Workspace() {
    std::string tmpl = (fs::temp_directory_path() / "vigo_fuzz_XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr)
      throw std::runtime_error("fuzz: cannot make a temporary directory");
    root = tmpl;
    const fs::path src = VIGO_SOURCE_DIR;
    fs::create_directories(root / "s" / "sweeps");
    fs::create_symlink(src / "configs", root / "configs");
    for (const fs::path& d : {root / "s", root / "s" / "sweeps"}) {
      linkAll(src / "scenarios", d);
      linkAll(src / "tests" / "data", d);
    }
  }
  ~Workspace() {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
  fs::path scenarios() const { return root / "s"; }
};

inline Workspace& workspace() {
  static Workspace w;
  return w;
}

inline void writeFile(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("fuzz: cannot write " + path.string());
}

inline std::string_view asText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs `body`; the project's bad-input errors are an accepted outcome, anything else is not
// (the results database target also accepts vigo::StoreError, inside its body).
template <class Body>
int acceptOrRefuse(Body&& body) {
  try {
    body();
  } catch (const vigo::ConfigError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}

}  // namespace vigo::fuzz
