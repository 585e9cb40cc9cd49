#include <catch2/catch.hpp>
#include <Eigen/LU>
#include <complex>

#include "core/polynomial.h"
#include "core/state_space.h"
#include "core/transfer_function.h"
#include "test_support.h"

using namespace heavekit;

TEST_CASE("polynomial coefficients are highest power first and leading zeros are stripped") {
  const Polynomial p({0.0, 0.0, 1.0, 2.0, 3.0});
  CHECK(p.degree() == 2);
  CHECK(p(std::complex<double>(2.0, 0.0)).real() == Approx(4 + 4 + 3));
  CHECK(Polynomial({0.0}).is_zero());
  CHECK(Polynomial({0.0}).degree() == -1);
}

TEST_CASE("product, sum and reflection") {
  const Polynomial a({1.0, 1.0}), b({1.0, -2.0});  // (s+1)(s-2) = s² - s - 2
  CHECK((a * b).coefficients() == std::vector<double>{1.0, -1.0, -2.0});
  CHECK((a + b).coefficients() == std::vector<double>{2.0, -1.0});
  CHECK(Polynomial({1.0, 2.0, 3.0, 4.0}).reflected().coefficients() == std::vector<double>{-1.0, 2.0, -3.0, 4.0});
}

TEST_CASE("roots from the companion matrix, including roots at the origin") {
  // (s+1)(s+2)(s²+2s+5) s²
  const Polynomial p = Polynomial({1.0, 3.0, 2.0}) * Polynomial({1.0, 2.0, 5.0}) * Polynomial({1.0, 0.0, 0.0});
  auto r = p.roots();
  REQUIRE(r.size() == 6);
  int at_origin = 0;
  for (auto z : r) {
    CHECK(std::abs(p(z)) < 1e-9);
    if (z == std::complex<double>(0.0, 0.0)) ++at_origin;
  }
  CHECK(at_origin == 2);
}

TEST_CASE("imaginary-axis evaluation without std::complex matches the complex one") {
  const std::vector<double> c{2.0, -1.0, 0.5, 3.0, -4.0};
  double re = 0, im = 0;
  poly_eval_imag_axis(c, 0.7, re, im);
  const auto z = Polynomial(c)(std::complex<double>(0.0, 0.7));
  CHECK(re == Approx(z.real()).epsilon(1e-15));
  CHECK(im == Approx(z.imag()).epsilon(1e-15));
}

TEST_CASE("stability classification: stable, marginal, unstable") {
  CHECK(TransferFunction({1.0}, {1.0, 3.0, 2.0}).stability() == Stability::stable);
  CHECK(TransferFunction({1.0}, {1.0, 0.0, 4.0}).stability() == Stability::marginal);  // ±2i
  CHECK(TransferFunction({1.0}, {1.0, 1.0, 0.0}).stability() == Stability::marginal);  // pole at 0
  CHECK(TransferFunction({1.0}, {1.0, -0.1, 4.0}).stability() == Stability::unstable);
  CHECK_THROWS_AS(TransferFunction({1.0}, {0.0}), std::invalid_argument);
}

TEST_CASE("the balanced state-space realization has the transfer function's frequency response") {
  const TransferFunction h({0.3, -2.0, 1.0, 5.0}, {2.0, 1.0, 7.0, 3.0, 9.0});
  const StateSpace ss = realize(h);
  REQUIRE(ss.order() == 4);
  for (double w : {0.01, 0.3, 1.0, 2.7, 40.0}) {
    const std::complex<double> s(0.0, w);
    const Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(4, 4) - ss.A.cast<std::complex<double>>();
    const std::complex<double> g = (ss.C.cast<std::complex<double>>() *
                                    M.partialPivLu().solve(ss.B.cast<std::complex<double>>()))(0) + ss.D;
    CHECK(std::abs(g - h(s)) < 1e-12 * std::abs(h(s)));
  }
  CHECK_THROWS_AS(realize(TransferFunction({1.0, 0.0, 0.0}, {1.0, 1.0})), std::invalid_argument);
}

TEST_CASE("phase unwrapping is continuous along the grid") {
  const TransferFunction h({1.0, 0.0, 0.0}, {1.0, 0.4, 0.08, 0.008, 0.0004});  // a heave filter
  std::vector<double> w;
  for (int i = 0; i < 200; ++i) w.push_back(1e-3 * std::pow(10.0, 4.0 * i / 199.0));
  const auto phase = phase_unwrapped_deg(h, w);
  for (std::size_t i = 1; i < phase.size(); ++i) CHECK(std::abs(phase[i] - phase[i - 1]) < 30.0);
  CHECK(phase.front() == Approx(180.0).margin(3.0));  // s² at low frequency
  CHECK(phase.back() == Approx(-180.0).margin(3.0));  // 1/s² at high frequency
}
