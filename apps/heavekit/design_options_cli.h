#pragma once
// Command-line options mapping onto design::DesignOptions (shared by optimize and lookup).
#include <CLI/CLI.hpp>

#include "design/options.h"

namespace heavekit::cli {

struct DesignCli {
  design::SeaState sea;
  design::DesignOptions options;
  std::vector<double> weights{1, 1, 1}, ratios{0.75, 1.5};

  void add_sea_state(CLI::App& app);
  void add_design(CLI::App& app);
  // Copies the list options in and validates; throws std::invalid_argument with the field.
  void finalize();
};

}  // namespace heavekit::cli
