// The pole-zero design problem: cost, gradients, constraints, optimality, cross-check.
#include <catch2/catch.hpp>
#include <Eigen/Core>
#include <random>
#include <unsupported/Eigen/AutoDiff>

#include <nlohmann/json.hpp>

#include "design/ipopt_solver.h"
#include "design/point_design.h"
#include "io/atomic_file.h"
#include "test_support.h"

using namespace heavekit;
using namespace heavekit::design;
using heavekit::test::rel_diff;

namespace {
const SeaState kPaperSea{0.63, 3.0, 1e-4};
}

TEST_CASE("the templated pole-zero cost equals (31) evaluated on the transfer function") {
  const DesignOptions options;
  for (auto u : {PoleZeroVariables{std::log(0.1), 0.9, -2.0, -0.25}, PoleZeroVariables{std::log(0.4), 1.7, -0.1, -5.0}}) {
    double J = 0.0;
    REQUIRE(pole_zero_cost(u.data(), kPaperSea, options.cost, options.zeta, J));
    const Design d = pole_zero_from_variables(kPaperSea, options, u);
    CHECK(rel_diff(J, cost(d.transfer_function(options.zeta), kPaperSea, options.cost)) < 1e-12);
  }
}

TEST_CASE("automatic-differentiation gradients match central differences") {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 4, 1>>;
  const DesignOptions options;
  const PoleZeroVariables u{std::log(0.15), 1.1, -1.3, -0.6};
  AD x[4];
  for (int i = 0; i < 4; ++i) x[i] = AD(u[i], 4, i);
  AD J;
  REQUIRE(pole_zero_cost(x, kPaperSea, options.cost, options.zeta, J));
  for (int i = 0; i < 4; ++i) {
    PoleZeroVariables up = u, down = u;
    const double h = 1e-6;
    up[i] += h;
    down[i] -= h;
    double Jp = 0, Jm = 0;
    pole_zero_cost(up.data(), kPaperSea, options.cost, options.zeta, Jp);
    pole_zero_cost(down.data(), kPaperSea, options.cost, options.zeta, Jm);
    CHECK(rel_diff(J.derivatives()(i), (Jp - Jm) / (2 * h)) < 1e-6);
  }
}

TEST_CASE("at ωp = 0.63, Ap = 3 m, σn² = 1e-4 the pole-zero design cuts J by at least 70 % within its constraints") {
  const DesignOptions options;
  const PointDesign p = design_point(kPaperSea, options, nullptr);
  CHECK(p.pole_zero.J <= 0.3 * p.standard.J);
  CHECK(p.pole_zero.stable);
  CHECK(p.pole_zero.admissible);
  CHECK(p.solve.status == "ok");
  const Constraints& c = options.constraints;
  const double wc = p.pole_zero.omega_c_rad_s;
  CHECK(wc / kPaperSea.omega_p_rad_s >= c.omega_c_ratio_min);
  CHECK(wc / kPaperSea.omega_p_rad_s <= c.omega_c_ratio_max);
  CHECK(p.pole_zero.gain >= c.gain_min - 1e-12);
  CHECK(p.pole_zero.gain <= c.gain_max + 1e-12);
  CHECK(p.pole_zero.pole_rad_s <= -c.pole_ratio_min * wc * (1 - 1e-9));
  CHECK(p.pole_zero.zero_rad_s <= c.zero_ratio_max * wc + 1e-12);
  CHECK(p.pole_zero.gain * p.pole_zero.zero_rad_s / p.pole_zero.pole_rad_s >= c.band_gain_min * (1 - 1e-9));
  CHECK(std::isfinite(p.pole_zero.settling_time_s));
  // H is Hpz with K = 1, z = p: the standard design, scored by (31), is never better.
  CHECK(p.pole_zero.J <= p.standard.J);
  CHECK(p.pole_zero.variance_check_rel_diff < 1e-12);
}

TEST_CASE("the table's design is within 1e-6 of the best of many independent starts, at sampled grid points") {
  const std::string text = io::read_file(std::string(HEAVEKIT_SOURCE_DIR) + "/tables/heave_tables.json");
  const auto tables = nlohmann::json::parse(text);
  const DesignOptions options;  // tables/default.json uses the defaults
  std::mt19937_64 rng(31);
  std::uniform_int_distribution<std::size_t> pick(0, tables["points"].size() - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double lo[4] = {std::log(options.constraints.omega_c_ratio_min), options.constraints.gain_min,
                        options.constraints.zero_ratio_min, -options.constraints.pole_ratio_max};
  const double hi[4] = {std::log(options.constraints.omega_c_ratio_max), options.constraints.gain_max,
                        options.constraints.zero_ratio_max, -options.constraints.pole_ratio_min};
  for (int sample = 0; sample < 8; ++sample) {
    const auto& point = tables["points"][pick(rng)];
    const SeaState sea{point["sea_state"]["omega_p_rad_s"], point["sea_state"]["amplitude_m"], point["sea_state"]["sigma2"],
                       point["sea_state"]["drift_m2_s5"]};
    const double J_table = point["families"]["pole_zero"]["J"];
    double best = INFINITY;
    for (int start = 0; start < 40; ++start) {
      PoleZeroVariables u;
      for (int i = 0; i < 4; ++i) u[i] = lo[i] + (hi[i] - lo[i]) * unit(rng);
      u[1] = std::max(u[1], 1.0);  // start feasible for the band-gain constraint
      u[2] = std::min(u[2], u[3]);
      int evaluations = 0;
      std::string status;
      best = std::min(best, solve_pole_zero_from(sea, options, u, evaluations, status));
    }
    INFO("ωp " << sea.omega_p_rad_s << " Ap " << sea.amplitude_m << " σn² " << sea.sigma2);
    CHECK(J_table <= best * (1 + 1e-6));
  }
}

TEST_CASE("Ipopt solves the same problem to the same J") {
  DesignOptions options;
  options.solver.starts = 3;
  for (const SeaState& sea : {kPaperSea, SeaState{1.5, 0.5, 1e-6}}) {
    SolveReport report;
    const Design nlopt = pole_zero_design(sea, options, nullptr, report);
    const IpoptResult ipopt = solve_pole_zero_ipopt(sea, options);
    CHECK(ipopt.status == "ok");
    CHECK(rel_diff(ipopt.J, nlopt.J) < 1e-6);
  }
}

TEST_CASE("a settling-time bound is met by raising the cutoff") {
  DesignOptions options;
  const PointDesign free = design_point(kPaperSea, options, nullptr);
  options.constraints.settling_max_s = 0.7 * free.pole_zero.settling_time_s;
  SolveReport report;
  const Design bounded = pole_zero_design(kPaperSea, options, nullptr, report);
  CHECK(bounded.settling_time_s <= *options.constraints.settling_max_s);
  CHECK(bounded.omega_c_rad_s > free.pole_zero.omega_c_rad_s);
  CHECK(bounded.J >= free.pole_zero.J);
  CHECK(report.min_constraint_margin >= 0.0);
}

TEST_CASE("design options name the bad field") {
  DesignOptions o;
  o.constraints.gain_min = 3.0;
  CHECK_THAT(o.validate(), Catch::Contains("gain_min"));
  o = DesignOptions{};
  o.cost.frequency_ratios = {1.2, 1.5};
  CHECK_THAT(o.validate(), Catch::Contains("frequency_ratios[0]"));
  o = DesignOptions{};
  o.solver.local_algorithm = "newton";
  CHECK_THAT(o.validate(), Catch::Contains("newton"));
  o = DesignOptions{};
  o.cost.error_power = 3;
  CHECK_THAT(o.validate(), Catch::Contains("error_power"));
}
