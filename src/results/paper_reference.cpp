#include "results/paper_reference.h"

namespace vigo {

const std::vector<PaperTableRow>& paperTableII() {
  static const std::vector<PaperTableRow> rows = {
      {"ego", "EGO-Planner", 420, 133, 9, 278, "31.67 %", "2.14 %", "66.19 %"},
      {"vigo_no_vision", "ViGO w/o Vision", 420, 145, 4, 271, "34.52 %", "0.95 %", "64.53 %"},
      {"vigo_no_rh", "ViGO w/o RH", 420, 30, 20, 370, "7.14 %", "4.76 %", "88.10 %"},
      {"vigo", "ViGO", 420, 6, 25, 389, "1.43 %", "5.95 %", "92.62 %"},
  };
  return rows;
}

const PaperTableRow* paperTableIIRow(const std::string& method) {
  // The paper's simulated ViGO took its moving obstacles from the authors' ground-truth "fake
  // detector": its row is the reference of vigo_fake as much as of vigo (vision detector).
  const std::string name = method == "vigo_fake" ? "vigo" : method;
  for (const auto& row : paperTableII())
    if (row.method == name) return &row;
  return nullptr;
}

}  // namespace vigo
