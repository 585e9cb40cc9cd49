#pragma once
// From a sea state to a filter design, through the generated tables: the lookup a
// controller runs when its sea-state estimate changes.
#include "heavekit/runtime/discrete_filter.h"
#include "heavekit/runtime/table_interpolation.h"

namespace heavekit::runtime {

enum LookupStatus : unsigned {
  lookup_ok = 0,
  omega_p_out_of_range = 1u << 0,   // clamped to the table's ωp edge
  amplitude_out_of_range = 1u << 1, // clamped to the table's Ap edge
  sigma2_out_of_range = 1u << 2,    // clamped to the table's σn² edge
  spectral_unavailable = 1u << 3,   // the spectral variant was asked of a table without it: the (31) design given
};

template <class T>
struct TableLookup {
  FilterDesign<T> design;
  unsigned status = lookup_ok;
};

// Non-owning view of a design table: the grid and one parameter column per design
// quantity, each grid.size() long, row-major as in the generated header.
struct DesignTableView {
  GridView grid;
  double zeta = 0.70710678118654752;
  const double* standard_omega_c_rad_s = nullptr;
  const double* lead_lag_omega_c_rad_s = nullptr;
  const double* lead_lag_v = nullptr;
  const double* lead_lag_w_rad_s = nullptr;
  const double* zero_displacement_omega_c_rad_s = nullptr;
  const double* zero_displacement_a_rad_s = nullptr;
  const double* pole_zero_omega_c_rad_s = nullptr;
  const double* pole_zero_gain = nullptr;
  const double* pole_zero_zero_rad_s = nullptr;
  const double* pole_zero_pole_rad_s = nullptr;
  // The spectral variants (the same families re-optimized for the spectrum-weighted error),
  // in the same order; null in tables without them.
  const double* spectral[10] = {};
  bool has_spectral() const noexcept {
    for (const double* c : spectral)
      if (!c) return false;
    return true;
  }
};

// The view of a generated header's tables: view_of<heavekit::tables::Table>().
template <class Table>
DesignTableView view_of() noexcept {
  static_assert(Table::pole_zero_gain.size() ==
                    Table::omega_p_rad_s.size() * Table::amplitude_m.size() * Table::sigma2_m2_s3.size(),
                "table arrays do not match the grid");
  DesignTableView v;
  v.grid = {{{Table::omega_p_rad_s.data(), Table::omega_p_rad_s.size(), Table::omega_p_log_spacing},
             {Table::amplitude_m.data(), Table::amplitude_m.size(), Table::amplitude_log_spacing},
             {Table::sigma2_m2_s3.data(), Table::sigma2_m2_s3.size(), Table::sigma2_log_spacing}}};
  v.zeta = Table::zeta;
  v.standard_omega_c_rad_s = Table::standard_omega_c_rad_s.data();
  v.lead_lag_omega_c_rad_s = Table::lead_lag_omega_c_rad_s.data();
  v.lead_lag_v = Table::lead_lag_v.data();
  v.lead_lag_w_rad_s = Table::lead_lag_w_rad_s.data();
  v.zero_displacement_omega_c_rad_s = Table::zero_displacement_omega_c_rad_s.data();
  v.zero_displacement_a_rad_s = Table::zero_displacement_a_rad_s.data();
  v.pole_zero_omega_c_rad_s = Table::pole_zero_omega_c_rad_s.data();
  v.pole_zero_gain = Table::pole_zero_gain.data();
  v.pole_zero_zero_rad_s = Table::pole_zero_zero_rad_s.data();
  v.pole_zero_pole_rad_s = Table::pole_zero_pole_rad_s.data();
  const double* spectral[10] = {Table::spectral_standard_omega_c_rad_s.data(), Table::spectral_lead_lag_omega_c_rad_s.data(),
                                Table::spectral_lead_lag_v.data(), Table::spectral_lead_lag_w_rad_s.data(),
                                Table::spectral_zero_displacement_omega_c_rad_s.data(), Table::spectral_zero_displacement_a_rad_s.data(),
                                Table::spectral_pole_zero_omega_c_rad_s.data(), Table::spectral_pole_zero_gain.data(),
                                Table::spectral_pole_zero_zero_rad_s.data(), Table::spectral_pole_zero_pole_rad_s.data()};
  for (int i = 0; i < 10; ++i) v.spectral[i] = spectral[i];
  return v;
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
  auto at = [&](const double* column) { return interpolate(grid, column, pos); };
  const double* const paper[10] = {table.standard_omega_c_rad_s, table.lead_lag_omega_c_rad_s, table.lead_lag_v,
                                   table.lead_lag_w_rad_s, table.zero_displacement_omega_c_rad_s,
                                   table.zero_displacement_a_rad_s, table.pole_zero_omega_c_rad_s, table.pole_zero_gain,
                                   table.pole_zero_zero_rad_s, table.pole_zero_pole_rad_s};
  const double* const* c = spectral && table.has_spectral() ? table.spectral : paper;
  if (spectral && !table.has_spectral()) out.status |= spectral_unavailable;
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
    case FilterFamily::pole_zero:
      d.omega_c_rad_s = at(c[6]);
      d.gain = at(c[7]);
      d.zero_rad_s = at(c[8]);
      d.pole_rad_s = at(c[9]);
      break;
  }
  return out;
}

}  // namespace heavekit::runtime
