// Problem files: the recorded planning problems (planning/planning_problem.h) on disk.
// `vigo record-problems` writes them; bench_planning and bench_ego read them.
#pragma once

#include <string>
#include <vector>

#include "planning/planning_problem.h"

namespace vigo {

// Binary file (little-endian, magic "VIGOPROB", version 1; maps run-length encoded).
// Written to a temporary file and renamed, so a failed write never leaves a partial file.
// Errors (std::invalid_argument: bad input, exit code 2) name the file and what was wrong.
void writeProblemSet(const std::string& path, const ProblemSet& set);
ProblemSet readProblemSet(const std::string& path);

// Problems alone in the file's layout, for passing them between processes: decodeProblems
// returns exactly what was encoded (non-finite numbers included), so a set written from
// decoded problems is the same bytes as one written from the originals.
std::string encodeProblems(const std::vector<RecordedProblem>& problems);
std::vector<RecordedProblem> decodeProblems(const std::string& bytes);

}  // namespace vigo
