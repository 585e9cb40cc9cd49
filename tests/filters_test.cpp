#include <catch2/catch.hpp>

#include "filters/families.h"
#include "test_support.h"

using namespace heavekit;
using heavekit::test::rel_diff;

TEST_CASE("the standard filter's relative error matches the exact form of (7)") {
  for (double wc : {0.01, 0.1, 0.5}) {
    for (double wp : {0.2, 0.63, 2.0}) {
      const double exact = std::sqrt(std::pow(wc, 8) + 8 * std::pow(wp, 6) * wc * wc) / (std::pow(wp, 4) + std::pow(wc, 4));
      CHECK(rel_diff(relative_error(transfer_function(StandardFilter{wc}), wp), exact) < 1e-12);
    }
  }
}

TEST_CASE("each family's transfer function has the printed structure") {
  const double wc = 0.08;
  const auto h = transfer_function(StandardFilter{wc});
  CHECK(h.numerator().coefficients() == std::vector<double>{1.0, 0.0, 0.0});
  CHECK(h.denominator().degree() == 4);
  const auto ll = transfer_function(LeadLagFilter{wc, 1.5, 0.2});
  CHECK(ll.denominator().degree() == 5);
  CHECK(ll.numerator().degree() == 3);
  // Hpz with K = 1, z = p is H exactly (the point the sweep relies on).
  const auto pz = transfer_function(PoleZeroFilter{wc, 1.0, -0.3, -0.3});
  for (double w : {0.01, 0.2, 3.0}) CHECK(std::abs(pz.at_frequency(w) - h.at_frequency(w)) < 1e-12 * std::abs(h.at_frequency(w)));
  // Hpz with K = v, z = -w, p = -vw is Hll.
  const auto pz_ll = transfer_function(PoleZeroFilter{wc, 1.5, -0.2, -0.3});
  for (double w : {0.01, 0.2, 3.0}) CHECK(std::abs(pz_ll.at_frequency(w) - ll.at_frequency(w)) < 1e-12 * std::abs(ll.at_frequency(w)));
  const auto zd = transfer_function(ZeroDisplacementFilter{wc, 0.2});
  CHECK(zd.numerator().coefficients() == std::vector<double>{1.0, 0.2, 0.0});
}

TEST_CASE("bad family parameters are rejected with the field's name") {
  CHECK_THROWS_WITH(transfer_function(StandardFilter{0.0}), Catch::Contains("omega_c_rad_s"));
  CHECK_THROWS_WITH(transfer_function(StandardFilter{-1.0}), Catch::Contains("-1"));
  CHECK_THROWS_WITH(transfer_function(StandardFilter{NAN}), Catch::Contains("omega_c_rad_s"));
  CHECK_THROWS_WITH(transfer_function(StandardFilter{0.1, 0.0}), Catch::Contains("zeta"));
  CHECK_THROWS_WITH(transfer_function(LeadLagFilter{0.1, NAN, 1.0}), Catch::Contains("v"));
  CHECK_THROWS_WITH(transfer_function(ZeroDisplacementFilter{0.1, INFINITY}), Catch::Contains("a_rad_s"));
  CHECK_THROWS_WITH(transfer_function(PoleZeroFilter{0.1, 1.0, 0.0, NAN}), Catch::Contains("pole_rad_s"));
  CHECK_THROWS_AS(family_from_cli_name("kalman"), std::invalid_argument);
  CHECK(family_from_cli_name("lead-lag") == Family::lead_lag);
  CHECK(family_from_cli_name("pole_zero") == Family::pole_zero);
}
