// The bare cascade, for its per-sample cost beside the whole adaptive filter's: the
// discrete filter alone (discrete_filter.h) at one design from the compiled-in table.
#include "cascade.h"

#include "heavekit/runtime/design_table.h"
#include "heavekit/runtime/discrete_filter.h"
#include HEAVEKIT_TABLE_HEADER
#ifdef HEAVEKIT_HIGHER_ORDER_HEADER
#include HEAVEKIT_HIGHER_ORDER_HEADER
#endif

namespace {
using namespace heavekit::runtime;
using Real = heavekit_real;
FilterCoefficients<Real> coefficients;
DiscreteHeaveFilter<Real> cascade;
}  // namespace

extern "C" int cascade_start(heavekit_family family, heavekit_real sample_rate_hz, heavekit_real omega_p_rad_s,
                             heavekit_real amplitude_m, heavekit_real sigma2_m2_s3) {
  DesignTableView view = view_of<heavekit::tables::Table>();
#ifdef HEAVEKIT_HIGHER_ORDER_HEADER
  static const HigherOrderTableView higher = view_of_higher_order<heavekit::tables::higher_order::Table>();
  view.higher_order = &higher;
#endif
  const TableLookup<Real> d =
      lookup_design(view, static_cast<FilterFamily>(family), omega_p_rad_s, amplitude_m, sigma2_m2_s3);
  coefficients = make_coefficients(d.design, Real(1) / sample_rate_hz, omega_p_rad_s);
  cascade.reset();
  return coefficients.valid && !(d.status & (family_unavailable | higher_order_unavailable)) ? 0 : 1;
}

extern "C" heavekit_real cascade_step(heavekit_real u_m_s2) { return cascade.step(coefficients, u_m_s2).heave_m; }
