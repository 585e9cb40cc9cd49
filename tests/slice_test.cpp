// Headers sized for a controller (issue 19): the sweep's output section picks the families,
// the spectral variants and the constants' precision; a σn² slice for one IMU. A slice on a
// σn² node must give the full tables' designs exactly; one at an IMU's own σn² must give
// designs as good as the full table's interpolation.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "codegen/table_reader.h"
#include "design/cost.h"
#include "design/options.h"
#include "filters/families.h"
#include "../tables/heave_tables.hpp"
#include "heavekit/runtime/adaptive_heave_filter.h"
#include "io/atomic_file.h"
#include "sweep/config.h"
#include "test_support.h"

using namespace heavekit;
namespace ht = heavekit::tables;

#ifndef HEAVEKIT_SANITIZED  // two sweeps through the CLI: CI's Release run covers them
namespace {

namespace fs = std::filesystem;

std::string temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("heavekit_slice_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

// tables/default.json with its σn² axis cut to one value and the given output section.
std::string slice_config(double sigma2, const nlohmann::json& output) {
  nlohmann::json c = nlohmann::json::parse(io::read_file(std::string(HEAVEKIT_SOURCE_DIR) + "/tables/default.json"));
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", sigma2);
  c["axes"]["sigma2_m2_s3"] = {{"min", nlohmann::json::parse(text)}, {"max", nlohmann::json::parse(text)}, {"count", 1}, {"spacing", "log"}};
  c["output"] = output;
  c["interpolation_samples"] = 0;
  c.erase("higher_order");
  return c.dump(1);
}

codegen::LoadedTables run_slice(const std::string& dir, double sigma2, const nlohmann::json& output) {
  const std::string config = dir + "/slice.json";
  std::ofstream(config) << slice_config(sigma2, output);
  const auto r = test::run_cli("sweep --quiet --config " + config + " --out " + dir + " --jobs 2");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  return codegen::load_tables(io::read_file(dir + "/" + output.at("json").get<std::string>()), "slice");
}

}  // namespace

TEST_CASE("a slice on a σn² node gives exactly the full tables' pole-zero designs at its points") {
  const std::string dir = temp_dir("node");
  const std::size_t k = 9;  // σn² ≈ 1e-6
  const nlohmann::json output = {{"header", "slice.hpp"}, {"json", "slice_tables.json"}, {"families", {"pole_zero"}},
                                 {"spectral", false}};
  const codegen::LoadedTables slice = run_slice(dir, ht::sigma2_m2_s3[k], output);
  REQUIRE(slice.axes[2].size() == 1);
  REQUIRE(slice.axes[2][0] == ht::sigma2_m2_s3[k]);
  const std::array<double, ht::point_count>* full[4] = {&ht::pole_zero_omega_c_rad_s, &ht::pole_zero_gain,
                                                        &ht::pole_zero_zero_rad_s, &ht::pole_zero_pole_rad_s};
  std::size_t same = 0;
  for (std::size_t i = 0; i < ht::omega_p_count; ++i)
    for (std::size_t j = 0; j < ht::amplitude_count; ++j)
      for (int c = 0; c < 4; ++c) {
        const double a = slice.columns[6 + c][i * ht::amplitude_count + j];
        const double b = (*full[c])[(i * ht::amplitude_count + j) * ht::sigma2_count + k];
        same += a == b;
      }
  CHECK(same == 4 * ht::omega_p_count * ht::amplitude_count);
  // The header carries pole-zero alone, no spectral variants; the view says so at look-up.
  const std::string header = io::read_file(dir + "/slice.hpp");
  CHECK(header.find("inline constexpr bool has_pole_zero = true;") != std::string::npos);
  CHECK(header.find("inline constexpr bool has_standard = false;") != std::string::npos);
  CHECK(header.find("inline constexpr bool has_spectral = false;") != std::string::npos);
  CHECK(header.find("std::array<double, 168> standard_omega_c_rad_s") == std::string::npos);
  CHECK(header.find("spectral_pole_zero_gain") == std::string::npos);
  CHECK(header.find("std::array<double, " + std::to_string(ht::omega_p_count * ht::amplitude_count) + "> pole_zero_gain") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("a slice at an IMU's own σn² designs as well as the full table interpolates, in float too") {
  const std::string dir = temp_dir("imu");
  const double sigma2 = 1.731067e-7;  // 60 µg/√Hz, between the nodes 1e-7 and 2.15e-7
  const nlohmann::json output = {{"header", "slice.hpp"}, {"json", "slice_tables.json"}, {"families", {"pole_zero"}},
                                 {"spectral", false}, {"precision", "float"}};
  const codegen::LoadedTables slice = run_slice(dir, sigma2, output);
  const runtime::DesignTableView full = runtime::view_of<ht::Table>();
  const design::DesignOptions options =
      sweep::parse_config(io::read_file(std::string(HEAVEKIT_SOURCE_DIR) + "/tables/default.json"), "default.json").design;
  double worst_full = 0.0;
  for (std::size_t i = 0; i < ht::omega_p_count; ++i)
    for (std::size_t j = 0; j < ht::amplitude_count; ++j) {
      const double wp = ht::omega_p_rad_s[i], ap = ht::amplitude_m[j];
      const design::SeaState sea{wp, ap, sigma2, ht::drift_m2_s5};
      const std::size_t p = i * ht::amplitude_count + j;
      const double J_slice = design::cost(transfer_function(PoleZeroFilter{slice.columns[6][p], slice.columns[7][p],
                                                                           slice.columns[8][p], slice.columns[9][p],
                                                                           ht::zeta}),
                                          sea, options.cost);
      const auto d = runtime::lookup_design(full, runtime::FilterFamily::pole_zero, wp, ap, sigma2).design;
      const double J_full = design::cost(
          transfer_function(PoleZeroFilter{d.omega_c_rad_s, d.gain, d.zero_rad_s, d.pole_rad_s, ht::zeta}), sea, options.cost);
      // The slice is optimal at its points: the full table's interpolation is no better, and
      // no worse than its own reported interpolation excess (heave_tables.json).
      CHECK(J_slice <= J_full * (1.0 + 1e-9));
      worst_full = std::fmax(worst_full, J_full / J_slice - 1.0);
    }
  const nlohmann::json reported = nlohmann::json::parse(io::read_file(std::string(HEAVEKIT_SOURCE_DIR) + "/tables/heave_tables.json"));
  CHECK(worst_full <= reported.at("interpolation").at("max_rel_excess_J").get<double>());
  // Float constants: each the nearest float to the double design, and 4 bytes a value.
  const std::string header = io::read_file(dir + "/slice.hpp");
  CHECK(header.find("inline constexpr std::array<float, " + std::to_string(ht::omega_p_count * ht::amplitude_count) + "> pole_zero_gain{") != std::string::npos);
  CHECK(header.find("inline constexpr bool float_constants = true;") != std::string::npos);
  fs::remove_all(dir);
}

#endif

TEST_CASE("a look-up for a family the header leaves out is refused with a status bit") {
  runtime::DesignTableView view = runtime::view_of<ht::Table>();
  view.standard_omega_c_rad_s = nullptr;  // as a header sliced to pole-zero leaves it
  view.lead_lag_omega_c_rad_s = nullptr;
  const auto refused = runtime::lookup_design(view, runtime::FilterFamily::standard, 0.63, 2.0, 1e-6);
  const auto pole_zero = runtime::lookup_design(view, runtime::FilterFamily::pole_zero, 0.63, 2.0, 1e-6);
  CHECK(refused.status == runtime::family_unavailable);
  CHECK(refused.design.family == runtime::FilterFamily::pole_zero);
  CHECK(refused.design.omega_c_rad_s == pole_zero.design.omega_c_rad_s);
  CHECK(pole_zero.status == runtime::lookup_ok);
  runtime::AdaptiveOptions<double> o;
  o.family = runtime::FilterFamily::lead_lag;
  runtime::AdaptiveHeaveFilter<double, 256> filter(view, o);
  const auto out = filter.step(9.80665);
  CHECK((out.status & runtime::heave_design_refused) != 0);
  CHECK((out.status & runtime::heave_out_of_table) == 0);
}

TEST_CASE("the output section's bad values are errors naming the field") {
  const std::string base = io::read_file(std::string(HEAVEKIT_SOURCE_DIR) + "/tables/default.json");
  const std::pair<nlohmann::json, std::string> cases[] = {
      {{{"families", {"pole_zero", "kalman"}}}, "output.families: unknown family \"kalman\""},
      {{{"families", nlohmann::json::array()}}, "output.families: must be a non-empty array"},
      {{{"families", {"pole_zero", "pole_zero"}}}, "output.families: family \"pole_zero\" named twice"},
      {{{"spectral", "yes"}}, "output.spectral: must be true or false"},
      {{{"precision", "half"}}, "output.precision: must be \"double\" or \"float\", got \"half\""},
  };
  for (const auto& [output, expect] : cases) {
    nlohmann::json c = nlohmann::json::parse(base);
    c["output"] = output;
    INFO(expect);
    CHECK_THROWS_WITH(sweep::parse_config(c.dump(), "bad.json"), Catch::Contains(expect));
  }
}
