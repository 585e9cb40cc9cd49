#pragma once
// The exact frequency response of the runtime's discrete cascade at z = e^{iωTs}, from its
// coefficients alone: the reference the discretization tests compare with H(iω).
#include <complex>

#include "heavekit/runtime/discrete_filter.h"

namespace heavekit::test {

inline std::complex<double> discrete_response(const runtime::FilterCoefficients<double>& c, double omega, double ts) {
  using cd = std::complex<double>;
  const cd z = std::exp(cd(0.0, omega * ts));
  // Section x(z) = (zI − I − M)⁻¹ N (1 + z) u(z), 2×2.
  auto section = [&](const runtime::Section2<double>& s, cd& x1, cd& x2, cd u) {
    const cd a11 = z - 1.0 - s.m11, a12 = -s.m12, a21 = -s.m21, a22 = z - 1.0 - s.m22;
    const cd det = a11 * a22 - a12 * a21, r1 = s.n1 * (1.0 + z) * u, r2 = s.n2 * (1.0 + z) * u;
    x1 = (a22 * r1 - a12 * r2) / det;
    x2 = (-a21 * r1 + a11 * r2) / det;
  };
  cd l, b;
  section(c.svf, l, b, 1.0);
  cd e = 1.0 - l - 2.0 * c.zeta * b + c.displaced * b;
  for (int j = 0; j < c.middle_count; ++j) {
    const runtime::MiddleSection<double>& m = c.middle[j];
    cd ml, mb;
    section(m.states, ml, mb, e);
    e = e - ml - 2.0 * m.zeta * mb + m.c_over_omega * mb + m.d_over_omega2 * ml;
  }
  const cd q = c.q_n * (1.0 + z) * e / (z - 1.0 - c.q_m);
  const cd f = c.fo_gain * e + c.fo_q * q;
  cd x, v;
  section(c.position, x, v, f);
  return x;
}

}  // namespace heavekit::test
