// A sweep file, read as `vigo sweep` reads it before running anything: loadSweep, the suite it
// names, and per value the varied suite, the method override and every method's resolved
// settings, and the value's text.
#include "fuzz_common.h"
#include "runner/episode_runner.h"
#include "runner/method_registry.h"
#include "runner/sweep.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = vigo::fuzz::workspace().scenarios() / "sweeps" / "fuzz_sweep.yaml";
  vigo::fuzz::writeFile(path, vigo::fuzz::asText(data, size));
  return vigo::fuzz::acceptOrRefuse([&] {
    const vigo::SweepSpec sweep = vigo::loadSweep(path.string());
    const vigo::SuiteSpec base = vigo::loadSuite(sweep.suite_file);
    const std::string configs = vigo::defaultConfigsDir(sweep.suite_file);
    const std::vector<std::string> methods = sweep.methods.empty() ? base.methods : sweep.methods;
    for (std::size_t i = 0; i < sweep.values.size(); ++i) {
      const vigo::SuiteSpec suite = vigo::sweepSuite(base, sweep, i);
      vigo::EpisodeRunner runner(suite, configs);
      runner.setMethodOverride(vigo::sweepOverride(sweep, i));
      for (const auto& m : methods) (void)runner.method(m).settings();
      (void)vigo::sweepValueText(sweep, i);
    }
  });
}
