// An environment file, read as a suite's `environments:` entry is (loadEnvironment: bounds,
// static shapes, the seeded forest, moving obstacles, start and goals).
#include "fuzz_common.h"
#include "sim/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = vigo::fuzz::workspace().scenarios() / "fuzz_env.yaml";
  vigo::fuzz::writeFile(path, vigo::fuzz::asText(data, size));
  return vigo::fuzz::acceptOrRefuse([&] { vigo::loadEnvironment(path.string()); });
}
