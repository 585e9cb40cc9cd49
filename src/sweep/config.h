#pragma once
// The sweep's configuration (tables/default.json), parsed strictly: unknown keys, missing
// required fields, wrong types and out-of-range values are errors naming the field.
#include <optional>
#include <string>
#include <vector>

#include "design/options.h"

namespace heavekit::sweep {

struct Axis {
  std::string name;  // omega_p_rad_s | amplitude_m | sigma2_m2_s3
  double min = 0.0, max = 0.0;
  int count = 0;
  bool log_spacing = true;
  std::vector<double> values() const;
};

// What the four-family header carries (issue 19): a controller's slice names its families,
// drops the spectral variants and stores float constants. The JSON always has everything.
struct OutputNames {
  std::string header = "heave_tables.hpp";
  std::string json = "heave_tables.json";
  bool standard = true, lead_lag = true, zero_displacement = true, pole_zero = true;  // output.families
  bool spectral = true;         // output.spectral: the spectral variants (computed only when true)
  bool float_constants = false;  // output.precision: "double" (default) or "float"
};

// The higher-order family's table (issue 10): dimensionless, over the two numbers the
// spectral error depends on, spanning what the (ωp, Ap, σn²) grid and the sensor reach.
struct HigherOrderSection {
  int order = 8;                  // 6, 8 or 10
  double points_per_decade = 2.0;  // on both axes
  double error_gain_max = 2.5;     // design/higher_order.h: the robustness cap
  int interpolation_samples = 24;  // off-grid points for the interpolation-quality figure
  std::string header = "heave_higher_order.hpp";
  std::string json = "heave_higher_order.json";
};

struct SweepConfig {
  Axis omega_p, amplitude, sigma2;
  design::DesignOptions design;
  OutputNames output;
  std::optional<HigherOrderSection> higher_order;  // `heavekit sweep-higher-order`
  int interpolation_samples = 100;  // off-grid sea states for the interpolation-quality figure
  std::string source_sha256;        // of the configuration file's bytes
  std::string source_name;          // as given on the command line
  std::size_t point_count() const {
    return static_cast<std::size_t>(omega_p.count) * amplitude.count * sigma2.count;
  }
};

// Throws std::invalid_argument("config: <field>: <problem>") on any bad input.
SweepConfig parse_config(const std::string& json_text, const std::string& source_name);

}  // namespace heavekit::sweep
