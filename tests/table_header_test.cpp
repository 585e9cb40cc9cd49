// The committed headers compile together under -Wall -Wextra -Wpedantic -Werror (set for this
// target in tests/CMakeLists.txt), and its tables interpolate to designs within 1 % of
// a direct optimization at off-grid sea states where a heave filter is useful.
#include "../tables/heave_tables.hpp"
#include "../tables/heave_higher_order.hpp"

#include <catch2/catch.hpp>

#include "design/point_design.h"
#include "heavekit/runtime/table_interpolation.h"

namespace ht = heavekit::tables;

static_assert(ht::point_count == ht::omega_p_count * ht::amplitude_count * ht::sigma2_count);
static_assert(ht::pole_zero_gain.size() == ht::point_count);
static_assert(ht::omega_p_rad_s.front() <= 0.15 && ht::omega_p_rad_s.back() >= 2.1, "periods 3 to 42 s");
static_assert(ht::amplitude_m.front() <= 0.1 && ht::amplitude_m.back() >= 8.0, "amplitudes 0.1 to 8 m");
static_assert(ht::higher_order::gain.size() == ht::higher_order::noise_number.size() * ht::higher_order::drift_number.size());
static_assert(ht::higher_order::drift_m2_s5 == ht::drift_m2_s5, "both tables for the same sensor");
static_assert(ht::sigma2_m2_s3.front() <= 1e-7 && ht::sigma2_m2_s3.back() >= 1e-2, "good and poor IMUs");

TEST_CASE("multilinear interpolation of the committed tables costs under 1 % of J where the filter is useful") {
  using namespace heavekit;
  const runtime::GridView grid{{{ht::omega_p_rad_s.data(), ht::omega_p_count, ht::omega_p_log_spacing},
                                {ht::amplitude_m.data(), ht::amplitude_count, ht::amplitude_log_spacing},
                                {ht::sigma2_m2_s3.data(), ht::sigma2_count, ht::sigma2_log_spacing}}};
  const design::DesignOptions options;
  int useful = 0;
  for (int n = 1; n <= 40; ++n) {
    // Golden-ratio sequence in the log box, different from the sweep's Halton samples.
    const double t[3] = {std::fmod(n * 0.6180339887, 1.0), std::fmod(n * 0.7548776662, 1.0), std::fmod(n * 0.5698402910, 1.0)};
    const double x[3] = {0.25 * std::pow(2.1 / 0.25, t[0]), 0.1 * std::pow(80.0, t[1]), 1e-7 * std::pow(1e5, t[2])};
    runtime::AxisPosition<double> pos[3];
    for (int k = 0; k < 3; ++k) {
      pos[k] = runtime::locate(grid.axes[k], x[k]);
      REQUIRE_FALSE(pos[k].clamped);
    }
    const double wc = runtime::interpolate(grid, ht::pole_zero_omega_c_rad_s.data(), pos);
    const PoleZeroFilter f{wc, runtime::interpolate(grid, ht::pole_zero_gain.data(), pos),
                           runtime::interpolate(grid, ht::pole_zero_zero_rad_s.data(), pos),
                           runtime::interpolate(grid, ht::pole_zero_pole_rad_s.data(), pos), ht::zeta};
    const TransferFunction h = transfer_function(f);
    CHECK(h.stability() == Stability::stable);
    const design::SeaState sea{x[0], x[1], x[2], ht::drift_m2_s5};
    design::SolveReport report;
    const design::PoleZeroVariables warm{std::log(wc / x[0]), f.gain, f.zero_rad_s / wc, f.pole_rad_s / wc};
    const double direct = design::pole_zero_design(sea, options, &warm, report).J;
    if (direct >= 0.5 * x[1] * x[1]) continue;  // worse than outputting zero: no filter serves this sea state
    ++useful;
    INFO("ωp " << x[0] << " Ap " << x[1] << " σn² " << x[2]);
    CHECK(design::cost(h, sea, options.cost) <= direct * 1.01);
  }
  CHECK(useful >= 25);
}
