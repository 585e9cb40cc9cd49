#pragma once
// From a sea state to a filter design, through the generated tables: the lookup a
// controller runs when its sea-state estimate changes.
#include "heavekit/runtime/discrete_filter.h"
#include "heavekit/runtime/table_interpolation.h"
#include <type_traits>

namespace heavekit::runtime {

enum LookupStatus : unsigned {
  lookup_ok = 0,
  omega_p_out_of_range = 1u << 0,   // clamped to the table's ωp edge
  amplitude_out_of_range = 1u << 1, // clamped to the table's Ap edge
  sigma2_out_of_range = 1u << 2,    // clamped to the table's σn² edge
  spectral_unavailable = 1u << 3,   // the spectral variant was asked of a table without it: the (31) design given
  higher_order_unavailable = 1u << 4,  // the higher order was asked of a view without its table: pole-zero given
  family_unavailable = 1u << 5,  // the family was asked of a table sliced without it (output.families):
                                 // refused, and the table's first family given (pole-zero if it has it)
};

template <class T>
struct TableLookup {
  FilterDesign<T> design;
  unsigned status = lookup_ok;
};

// Non-owning view of the higher-order family's table (sweep/higher_order_sweep.h): designs
// for ωp = 1 rad/s, Ap = 1 m over the noise number ν = σn²/(Ap² ωp³) and the drift number
// β = q/(Ap² ωp⁵), which are all its spectral error depends on. Frequencies scale with ωp.
struct HigherOrderTableView {
  GridView grid;  // axes ν, β (one point, 0, without drift) and a single-point third axis
  int pole_pairs = 0;
  double drift_m2_s5 = 0.0;  // the q its β stands for
  ColumnView gain;
  ColumnView omega_c_ratio;  // its pole-zero start's ωc/ωp
  ColumnView pole_omega_ratio[max_pole_pairs] = {};
  ColumnView pole_zeta[max_pole_pairs] = {};
  ColumnView zero_c_ratio[max_pole_pairs - 2] = {};
  ColumnView zero_d_ratio[max_pole_pairs - 2] = {};
};

// Non-owning view of a design table: the grid and one parameter column per design
// quantity, each grid.size() long, row-major as in the generated header. A header sliced for
// a controller (the sweep's output section) leaves families out: their columns are null.
struct DesignTableView {
  GridView grid;
  double zeta = 0.70710678118654752;
  ColumnView standard_omega_c_rad_s;
  ColumnView lead_lag_omega_c_rad_s;
  ColumnView lead_lag_v;
  ColumnView lead_lag_w_rad_s;
  ColumnView zero_displacement_omega_c_rad_s;
  ColumnView zero_displacement_a_rad_s;
  ColumnView pole_zero_omega_c_rad_s;
  ColumnView pole_zero_gain;
  ColumnView pole_zero_zero_rad_s;
  ColumnView pole_zero_pole_rad_s;
  // The spectral variants (the same families re-optimized for the spectrum-weighted error),
  // in the same order; null in tables without them (a sliced family's stay null too).
  ColumnView spectral[10] = {};
  const HigherOrderTableView* higher_order = nullptr;  // the higher-order family's table, if any
  bool has_spectral() const noexcept {
    for (const ColumnView& c : spectral)
      if (!c) return false;
    return true;
  }
  // The first column of each of the paper's families, in the order of FilterFamily.
  bool has_family(FilterFamily f) const noexcept {
    switch (f) {
      case FilterFamily::standard: return bool(standard_omega_c_rad_s);
      case FilterFamily::lead_lag: return bool(lead_lag_omega_c_rad_s);
      case FilterFamily::zero_displacement: return bool(zero_displacement_omega_c_rad_s);
      case FilterFamily::pole_zero: return bool(pole_zero_omega_c_rad_s);
      case FilterFamily::higher_order: return higher_order != nullptr;
    }
    return false;
  }
  // A family's spectral variant: all its spectral columns present.
  bool has_spectral(FilterFamily f) const noexcept {
    const int first[4] = {0, 1, 4, 6}, count[4] = {1, 3, 2, 4};
    const int i = static_cast<int>(f);
    if (i < 0 || i > 3) return false;
    for (int k = first[i]; k < first[i] + count[i]; ++k)
      if (!spectral[k]) return false;
    return true;
  }
};

// Sliced headers (issue 19) say which families and variants they carry; a full header from
// before the slicing has all of them and no flags, hence the fallbacks.
template <class Table, class = void>
struct table_flags {
  static constexpr bool standard = true, lead_lag = true, zero_displacement = true, pole_zero = true, spectral = true;
};
template <class Table>
struct table_flags<Table, std::void_t<decltype(Table::has_pole_zero)>> {
  static constexpr bool standard = Table::has_standard, lead_lag = Table::has_lead_lag,
                        zero_displacement = Table::has_zero_displacement, pole_zero = Table::has_pole_zero,
                        spectral = Table::has_spectral;
};

// The view of a generated header's tables: view_of<heavekit::tables::Table>(). The header's
// constants may be double or float (output.precision); families it leaves out stay null.
template <class Table>
DesignTableView view_of() noexcept {
  using flags = table_flags<Table>;
  constexpr std::size_t points = Table::omega_p_rad_s.size() * Table::amplitude_m.size() * Table::sigma2_m2_s3.size();
  DesignTableView v;
  v.grid = {{{Table::omega_p_rad_s.data(), Table::omega_p_rad_s.size(), Table::omega_p_log_spacing},
             {Table::amplitude_m.data(), Table::amplitude_m.size(), Table::amplitude_log_spacing},
             {Table::sigma2_m2_s3.data(), Table::sigma2_m2_s3.size(), Table::sigma2_log_spacing}}};
  v.zeta = Table::zeta;
  if constexpr (flags::standard) {
    static_assert(Table::standard_omega_c_rad_s.size() == points, "table arrays do not match the grid");
    v.standard_omega_c_rad_s = Table::standard_omega_c_rad_s.data();
    if constexpr (flags::spectral) v.spectral[0] = Table::spectral_standard_omega_c_rad_s.data();
  }
  if constexpr (flags::lead_lag) {
    static_assert(Table::lead_lag_v.size() == points, "table arrays do not match the grid");
    v.lead_lag_omega_c_rad_s = Table::lead_lag_omega_c_rad_s.data();
    v.lead_lag_v = Table::lead_lag_v.data();
    v.lead_lag_w_rad_s = Table::lead_lag_w_rad_s.data();
    if constexpr (flags::spectral) {
      v.spectral[1] = Table::spectral_lead_lag_omega_c_rad_s.data();
      v.spectral[2] = Table::spectral_lead_lag_v.data();
      v.spectral[3] = Table::spectral_lead_lag_w_rad_s.data();
    }
  }
  if constexpr (flags::zero_displacement) {
    static_assert(Table::zero_displacement_a_rad_s.size() == points, "table arrays do not match the grid");
    v.zero_displacement_omega_c_rad_s = Table::zero_displacement_omega_c_rad_s.data();
    v.zero_displacement_a_rad_s = Table::zero_displacement_a_rad_s.data();
    if constexpr (flags::spectral) {
      v.spectral[4] = Table::spectral_zero_displacement_omega_c_rad_s.data();
      v.spectral[5] = Table::spectral_zero_displacement_a_rad_s.data();
    }
  }
  if constexpr (flags::pole_zero) {
    static_assert(Table::pole_zero_gain.size() == points, "table arrays do not match the grid");
    v.pole_zero_omega_c_rad_s = Table::pole_zero_omega_c_rad_s.data();
    v.pole_zero_gain = Table::pole_zero_gain.data();
    v.pole_zero_zero_rad_s = Table::pole_zero_zero_rad_s.data();
    v.pole_zero_pole_rad_s = Table::pole_zero_pole_rad_s.data();
    if constexpr (flags::spectral) {
      v.spectral[6] = Table::spectral_pole_zero_omega_c_rad_s.data();
      v.spectral[7] = Table::spectral_pole_zero_gain.data();
      v.spectral[8] = Table::spectral_pole_zero_zero_rad_s.data();
      v.spectral[9] = Table::spectral_pole_zero_pole_rad_s.data();
    }
  }
  return v;
}

// The higher-order design for a sea state: the table's design at the nearest (log ν, log β)
// grid point, its frequencies scaled by ωp. Not interpolated: neighbouring optima of an
// eighth-order filter can be different local optima, and a blend of two good filters can be
// a poor one (E up to 74 to 200 times, measured: docs/limit.md); the nearest point's design
// is optimal for a sea state within a quarter of a decade: E up 1.9 % median, 15.6 % at most.
template <class T>
FilterDesign<T> higher_order_design_at(const HigherOrderTableView& ho, T omega_p_rad_s, T amplitude_m, T sigma2) noexcept {
  const T wp = omega_p_rad_s, a2 = amplitude_m * amplitude_m;
  const T nu = sigma2 / (a2 * wp * wp * wp), beta = T(ho.drift_m2_s5) / (a2 * wp * wp * wp * wp * wp);
  AxisPosition<T> pos[3] = {locate(ho.grid.axes[0], nu), locate(ho.grid.axes[1], beta),
                            locate(ho.grid.axes[2], ho.grid.axes[2].count ? ho.grid.axes[2].values.at<T>(0) : T(0))};
  for (AxisPosition<T>& p : pos) p.fraction = p.fraction < T(0.5) ? T(0) : T(1);
  auto at = [&](ColumnView column) { return interpolate(ho.grid, column, pos); };
  FilterDesign<T> d;
  d.family = FilterFamily::higher_order;
  d.pole_pairs = ho.pole_pairs;
  d.gain = at(ho.gain);
  d.omega_c_rad_s = wp * at(ho.omega_c_ratio);
  for (int k = 0; k < ho.pole_pairs && k < max_pole_pairs; ++k) {
    d.pole_omega_rad_s[k] = wp * at(ho.pole_omega_ratio[k]);
    d.pole_zeta[k] = at(ho.pole_zeta[k]);
  }
  for (int j = 0; j + 2 < ho.pole_pairs && j + 2 < max_pole_pairs; ++j) {
    d.zero_c_rad_s[j] = wp * at(ho.zero_c_ratio[j]);
    d.zero_d_rad2_s2[j] = wp * wp * at(ho.zero_d_ratio[j]);
  }
  d.zeta = d.pole_zeta[0];
  return d;
}

// Multilinear in the sweep's (log) axes, clamped at the edges with status bits. `spectral`
// picks the spectral variant (the table must have them: has_spectral()).
template <class T>
TableLookup<T> lookup_design(const DesignTableView& table, FilterFamily family, T omega_p_rad_s, T amplitude_m,
                             T sigma2, bool spectral = false) noexcept {
  const GridView& grid = table.grid;
  const AxisPosition<T> pos[3] = {locate(grid.axes[0], omega_p_rad_s), locate(grid.axes[1], amplitude_m),
                                  locate(grid.axes[2], sigma2)};
  TableLookup<T> out;
  out.status = (pos[0].clamped ? omega_p_out_of_range : 0u) | (pos[1].clamped ? amplitude_out_of_range : 0u) |
               (pos[2].clamped ? sigma2_out_of_range : 0u);
  auto at = [&](ColumnView column) { return interpolate(grid, column, pos); };
  const ColumnView paper[10] = {table.standard_omega_c_rad_s, table.lead_lag_omega_c_rad_s, table.lead_lag_v,
                                   table.lead_lag_w_rad_s, table.zero_displacement_omega_c_rad_s,
                                   table.zero_displacement_a_rad_s, table.pole_zero_omega_c_rad_s, table.pole_zero_gain,
                                   table.pole_zero_zero_rad_s, table.pole_zero_pole_rad_s};
  if (family == FilterFamily::higher_order) {
    if (const HigherOrderTableView* ho = table.higher_order) {
      auto edge = [&](int k, T x) {  // the sea state clamped to the grid, as for the other families
        const AxisView& a = grid.axes[k];
        return a.count ? std::fmin(std::fmax(x, a.values.at<T>(0)), a.values.at<T>(a.count - 1)) : x;
      };
      const T wp = edge(0, omega_p_rad_s), ap = edge(1, amplitude_m), s2 = edge(2, sigma2);
      out.design = higher_order_design_at(*ho, wp, ap, s2);
      return out;
    }
    out.status |= higher_order_unavailable;
    family = FilterFamily::pole_zero;
    spectral = table.has_spectral(family);
  }
  if (!table.has_family(family)) {
    out.status |= family_unavailable;
    const FilterFamily order[4] = {FilterFamily::pole_zero, FilterFamily::standard, FilterFamily::lead_lag,
                                   FilterFamily::zero_displacement};
    for (FilterFamily f : order)
      if (table.has_family(f)) {
        family = f;
        break;
      }
    if (!table.has_family(family)) return out;  // an empty view: the zero design, refused
  }
  const bool use_spectral = spectral && table.has_spectral(family);
  const ColumnView* c = use_spectral ? table.spectral : paper;
  if (spectral && !use_spectral) out.status |= spectral_unavailable;
  FilterDesign<T>& d = out.design;
  d.family = family;
  d.zeta = T(table.zeta);
  switch (family) {
    case FilterFamily::standard: d.omega_c_rad_s = at(c[0]); break;
    case FilterFamily::lead_lag:
      d.omega_c_rad_s = at(c[1]);
      d.v = at(c[2]);
      d.w_rad_s = at(c[3]);
      break;
    case FilterFamily::zero_displacement:
      d.omega_c_rad_s = at(c[4]);
      d.a_rad_s = at(c[5]);
      break;
    case FilterFamily::higher_order:  // handled above
    case FilterFamily::pole_zero:
      d.omega_c_rad_s = at(c[6]);
      d.gain = at(c[7]);
      d.zero_rad_s = at(c[8]);
      d.pole_rad_s = at(c[9]);
      break;
  }
  return out;
}

// The view of a generated higher-order header: view_of_higher_order<heavekit::tables::HigherOrderTable>().
template <class Table>
HigherOrderTableView view_of_higher_order() noexcept {
  static_assert(Table::gain.size() == Table::noise_number.size() * Table::drift_number.size(),
                "higher-order table arrays do not match the grid");
  static_assert(Table::pole_pairs >= 3 && Table::pole_pairs <= max_pole_pairs, "higher order outside 6..10");
  HigherOrderTableView v;
  v.grid = {{{Table::noise_number.data(), Table::noise_number.size(), true},
             {Table::drift_number.data(), Table::drift_number.size(), Table::drift_number.size() > 1},
             {Table::single.data(), 1, false}}};
  v.pole_pairs = Table::pole_pairs;
  v.drift_m2_s5 = Table::drift_m2_s5;
  v.gain = Table::gain.data();
  v.omega_c_ratio = Table::omega_c_ratio.data();
  for (int k = 0; k < Table::pole_pairs; ++k) {
    v.pole_omega_ratio[k] = Table::pole_omega_ratio[k]->data();
    v.pole_zeta[k] = Table::pole_zeta[k]->data();
  }
  for (int j = 0; j + 2 < Table::pole_pairs; ++j) {
    v.zero_c_ratio[j] = Table::zero_c_ratio[j]->data();
    v.zero_d_ratio[j] = Table::zero_d_ratio[j]->data();
  }
  return v;
}

// Both generated headers in one view: view_with_higher_order<tables::Table, tables::higher_order::Table>().
// The higher-order view is a function-local static, so the returned view stays valid.
template <class Table, class HigherOrderTable>
DesignTableView view_with_higher_order() noexcept {
  static const HigherOrderTableView higher = view_of_higher_order<HigherOrderTable>();
  DesignTableView v = view_of<Table>();
  v.higher_order = &higher;
  return v;
}

}  // namespace heavekit::runtime
