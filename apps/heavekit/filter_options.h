#pragma once
// The family parameters shared by every subcommand that takes one filter design.
#include <CLI/CLI.hpp>
#include <optional>

#include "core/transfer_function.h"
#include "filters/families.h"

namespace heavekit::cli {

struct FilterOptions {
  std::string family = "standard";
  std::optional<double> omega_c, zeta, v, w, a, gain, zero, pole;
  std::optional<double> tune_at;  // ωp: lead-lag v, w by (19), (20); zero displacement a by (25)

  void add_to(CLI::App& app);
  // Throws std::invalid_argument naming the missing or bad option.
  Family parsed_family() const;
  TransferFunction build() const;
};

}  // namespace heavekit::cli
