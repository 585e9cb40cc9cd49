#pragma once
// Multilinear interpolation on a 3-axis lookup table (ωp, Ap, σn²), in log coordinates on
// log-spaced axes, clamped at the edges with an out-of-range flag. Non-owning views over
// constexpr arrays (Ceres' grid-view habit): no allocation, no exceptions.
//
// Table values are stored row-major: value(i0, i1, i2) = data[(i0 * n1 + i1) * n2 + i2].
#include <cmath>
#include <cstddef>

namespace heavekit::runtime {

// A column of table constants, double or float (the sweep's `output.precision`), read as T.
// One view type for both, converting at look-up rather than a view templated on the constant
// type: a look-up runs once per re-design (seconds apart), so the branch costs nothing
// measurable, while a template would multiply AdaptiveHeaveFilter and the C interface by
// the constant type. A float table on a float build converts nothing (no software double).
struct ColumnView {
  const double* f64 = nullptr;
  const float* f32 = nullptr;
  constexpr ColumnView() noexcept = default;
  constexpr ColumnView(std::nullptr_t) noexcept {}
  constexpr ColumnView(const double* p) noexcept : f64(p) {}
  constexpr ColumnView(const float* p) noexcept : f32(p) {}
  constexpr explicit operator bool() const noexcept { return f64 || f32; }
  template <class T>
  T at(std::size_t i) const noexcept {
    return f64 ? T(f64[i]) : T(f32[i]);
  }
  double operator[](std::size_t i) const noexcept { return at<double>(i); }  // for host code
};

struct AxisView {
  ColumnView values;  // ascending
  std::size_t count = 0;
  bool log_spacing = true;
};

template <class T>
struct AxisPosition {
  std::size_t index = 0;  // lower corner of the cell
  T fraction = T(0);      // in [0, 1] within the cell
  bool clamped = false;   // the query was outside the axis (or not a number)
};

template <class T>
AxisPosition<T> locate(const AxisView& axis, T x) noexcept {
  AxisPosition<T> p;
  if (axis.count < 2) {
    // A one-point axis is a slice for one IMU (or one sea): a query within 0.1 % of its value
    // is that IMU, written with other rounding (a data sheet's figure against the table's).
    const T v = axis.count ? axis.values.at<T>(0) : T(0);
    p.clamped = !(std::fabs(x - v) <= T(1e-3) * std::fabs(v));
    return p;
  }
  const std::size_t last = axis.count - 1;
  if (!(x > axis.values.at<T>(0))) {  // also catches NaN
    p.clamped = !(x == axis.values.at<T>(0));
    return p;
  }
  if (!(x < axis.values.at<T>(last))) {
    p.index = last - 1;
    p.fraction = T(1);
    p.clamped = !(x == axis.values.at<T>(last));
    return p;
  }
  std::size_t lo = 0, hi = last;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    if (axis.values.at<T>(mid) <= x) lo = mid;
    else hi = mid;
  }
  p.index = lo;
  const T a = axis.values.at<T>(lo), b = axis.values.at<T>(lo + 1);
  p.fraction = axis.log_spacing ? (std::log(x) - std::log(a)) / (std::log(b) - std::log(a)) : (x - a) / (b - a);
  return p;
}

struct GridView {
  AxisView axes[3];
  std::size_t size() const noexcept { return axes[0].count * axes[1].count * axes[2].count; }
};

// Blends the 8 corners of the cell at `pos` in `data` (a grid.size() array).
template <class T>
T interpolate(const GridView& grid, ColumnView data, const AxisPosition<T> (&pos)[3]) noexcept {
  const std::size_t n1 = grid.axes[1].count, n2 = grid.axes[2].count;
  T result = T(0);
  for (int corner = 0; corner < 8; ++corner) {
    std::size_t idx[3];
    T weight = T(1);
    for (int k = 0; k < 3; ++k) {
      const bool upper = (corner >> k) & 1;
      const bool single = grid.axes[k].count < 2;
      if (single && upper) {
        weight = T(0);
        break;
      }
      idx[k] = pos[k].index + (upper ? 1 : 0);
      weight *= single ? T(1) : (upper ? pos[k].fraction : T(1) - pos[k].fraction);
    }
    if (weight == T(0)) continue;
    result += weight * data.at<T>((idx[0] * n1 + idx[1]) * n2 + idx[2]);
  }
  return result;
}

}  // namespace heavekit::runtime
