// A method file with its `base:` chain, resolved as `vigo check` and `vigo bench` resolve
// configs/<name>.yaml (loadMethod), then what every episode makes of it: its settings text
// (stored in the database), its planner and its perception.
//
// The input is up to four files separated by lines "#---": fz0.yaml (the method loaded),
// fz1.yaml .. fz3.yaml, in a configs folder that also holds the shipped methods and the shared
// perception.yaml, so that `base: fz1` or `base: vigo` resolve.
#include "fuzz_common.h"
#include "runner/method_registry.h"

namespace fs = std::filesystem;

namespace {
const fs::path& configsDir() {
  static const fs::path dir = [] {
    const fs::path d = vigo::fuzz::workspace().root / "methods";
    fs::create_directories(d);
    for (const auto& e : fs::directory_iterator(fs::path(VIGO_SOURCE_DIR) / "configs"))
      fs::copy_file(e.path(), d / e.path().filename());
    return d;
  }();
  return dir;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path& dir = configsDir();
  // Split at "\n#---\n" into at most four files; files of missing parts are removed.
  std::vector<std::string_view> parts;
  std::string_view text = vigo::fuzz::asText(data, size);
  while (parts.size() < 3) {
    const std::size_t cut = text.find("\n#---\n");
    if (cut == std::string_view::npos) break;
    parts.push_back(text.substr(0, cut));
    text.remove_prefix(cut + 6);
  }
  parts.push_back(text);
  for (std::size_t i = 0; i < 4; ++i) {
    const fs::path p = dir / ("fz" + std::to_string(i) + ".yaml");
    if (i < parts.size())
      vigo::fuzz::writeFile(p, parts[i]);
    else
      fs::remove(p);
  }
  return vigo::fuzz::acceptOrRefuse([&] {
    const vigo::MethodSpec m = vigo::loadMethod("fz0", dir.string());
    (void)m.settings();
    (void)vigo::makePlanner(m);
    (void)vigo::rigExtraYawsDeg(m);
    (void)vigo::makeMethodPerception(m, vigo::Box3{vigo::Vec3(0, 0, 1.5), vigo::Vec3(20, 10, 3)});
  });
}
