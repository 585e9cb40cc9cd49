#pragma once
// The sweep's configuration (tables/default.json), parsed strictly: unknown keys, missing
// required fields, wrong types and out-of-range values are errors naming the field.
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

struct OutputNames {
  std::string header = "heave_tables.hpp";
  std::string json = "heave_tables.json";
};

struct SweepConfig {
  Axis omega_p, amplitude, sigma2;
  design::DesignOptions design;
  OutputNames output;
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
