// A suite file, read as `vigo check` and `vigo bench` read it (loadSuite, which also loads
// every environment it names: the shipped ones resolve beside it).
#include "fuzz_common.h"
#include "sim/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = vigo::fuzz::workspace().scenarios() / "fuzz_suite.yaml";
  vigo::fuzz::writeFile(path, vigo::fuzz::asText(data, size));
  return vigo::fuzz::acceptOrRefuse([&] { vigo::loadSuite(path.string()); });
}
