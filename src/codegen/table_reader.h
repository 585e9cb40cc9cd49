#pragma once
// Reads a table JSON written by `heavekit sweep` back into columns the runtime can view.
#include <string>
#include <vector>

#include "filters/families.h"
#include "heavekit/runtime/design_table.h"

namespace heavekit::codegen {

struct LoadedTables {
  std::string generated;  // line 1 of the file
  std::vector<double> axes[3];
  bool log_spacing[3] = {true, true, true};
  double zeta = 0.70710678118654752;
  double drift_m2_s5 = 0.0;  // q = qb + Δb²/T the designs assume (laws/drift.h)
  std::vector<double> columns[10];  // in DesignTableView's order
  std::vector<double> spectral_columns[10];  // the spectral variants, empty when the file has none
  runtime::DesignTableView view() const;
};

inline runtime::FilterFamily runtime_family(Family f) {
  switch (f) {
    case Family::standard: return runtime::FilterFamily::standard;
    case Family::lead_lag: return runtime::FilterFamily::lead_lag;
    case Family::zero_displacement: return runtime::FilterFamily::zero_displacement;
    case Family::pole_zero: return runtime::FilterFamily::pole_zero;
  }
  return runtime::FilterFamily::standard;
}

// Throws std::invalid_argument naming the file and the problem.
LoadedTables load_tables(const std::string& json_text, const std::string& name);

}  // namespace heavekit::codegen
