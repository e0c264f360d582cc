// The external reference the paper suite reproduces: Table II of the ViGO paper (counts out of
// 420 trajectories per method, DESIGN.md section 8).
#pragma once

#include <string>
#include <vector>

namespace vigo {

struct PaperTableRow {
  std::string method;  // our method name (configs/methods)
  std::string label;   // the paper's name for it
  int episodes{0};
  int collision{0};
  int freeze{0};
  int success{0};
  // The percentages exactly as printed in the paper. They are kept verbatim because one of
  // them does not follow from its count: 271 / 420 = 64.52 %, printed 64.53 %.
  std::string collision_text;
  std::string freeze_text;
  std::string success_text;
};

// The four rows in the paper's order (ego, vigo_no_vision, vigo_no_rh, vigo).
const std::vector<PaperTableRow>& paperTableII();
// The row of a method, or nullptr if the paper does not report it (vigo_fake, ViGO with the
// authors' simulated detector, gets ViGO's row: the paper's simulation used that detector).
const PaperTableRow* paperTableIIRow(const std::string& method);

}  // namespace vigo
