#pragma once
// JSON form of designs, shared by `optimize`, `sweep` and `lookup` so the shapes match.
#include <nlohmann/json.hpp>

#include "design/point_design.h"

namespace heavekit::codegen {

nlohmann::json to_json(const design::Design& d);
// {"families": {"standard": {...}, "lead_lag": {...}, ...}, "sea_state": {...}, "solver": {...}}
nlohmann::json to_json(const design::PointDesign& p);

}  // namespace heavekit::codegen
