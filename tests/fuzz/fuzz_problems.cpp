// A recorded problem file, read as bench_planning and bench_ego read it (readProblemSet),
// then the map queries every replay starts with, at the recorded start and goal.
#include "fuzz_common.h"
#include "runner/problem_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = vigo::fuzz::workspace().root / "fuzz.problems";
  vigo::fuzz::writeFile(path, vigo::fuzz::asText(data, size));
  return vigo::fuzz::acceptOrRefuse([&] {
    const vigo::ProblemSet set = vigo::readProblemSet(path.string());
    for (const auto& p : set.problems) {
      (void)p.map.isOccupied(p.start.position);
      (void)p.map.isInflatedOccupied(p.goal);
      (void)p.map.isUnknown(p.goal);
      (void)p.map.isInflatedOccupiedLine(p.start.position, p.goal);
    }
  });
}
