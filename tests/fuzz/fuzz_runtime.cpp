// libFuzzer: the runtime's per-sample step on arbitrary byte streams. The first bytes
// choose the options (family, sample rate, σn², sample type); then each record of the
// stream is an operation: a raw double (any bit pattern: NaN, Inf, denormals, huge), a
// scaled 16-bit sample, a burst of one value, or a reset. After every step the output must
// be finite and bounded, whatever came in; so must the delayed output's, run beside it.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "../../tables/heave_higher_order.hpp"
#include "../../tables/heave_tables.hpp"
#include "heavekit/runtime/adaptive_heave_filter.h"
#include "heavekit/runtime/delayed_heave.h"

namespace {
using namespace heavekit::runtime;

struct Reader {
  const std::uint8_t* data;
  std::size_t size, at = 0;
  bool more() const { return at < size; }
  std::uint8_t byte() { return at < size ? data[at++] : 0; }
  template <class U>
  U value() {
    U v{};
    unsigned char bytes[sizeof(U)] = {};
    for (std::size_t i = 0; i < sizeof(U); ++i) bytes[i] = byte();
    std::memcpy(&v, bytes, sizeof(U));
    return v;
  }
};

template <class T>
void exercise(Reader& in) {
  static const double rates[] = {10, 50, 100, 200, 1000};
  static const FilterFamily families[] = {FilterFamily::standard, FilterFamily::lead_lag, FilterFamily::zero_displacement,
                                          FilterFamily::pole_zero, FilterFamily::higher_order};
  static const DesignTableView view = view_with_higher_order<heavekit::tables::Table, heavekit::tables::higher_order::Table>();
  AdaptiveOptions<T> o;
  o.family = families[in.byte() % 5];
  o.sample_rate_hz = T(rates[in.byte() % 5]);
  o.sigma2 = T(std::pow(10.0, -8.0 + (in.byte() % 80) / 10.0));  // 1e-8 .. 1e0, beyond the table both ways
  o.adapt = in.byte() % 4 != 0;
  static AdaptiveHeaveFilter<T, 256> filter(view, o);
  filter = AdaptiveHeaveFilter<T, 256>(view, o);
  DelayedOptions<T> late;
  late.delay_s = T(1 + in.byte() % 16);
  static DelayedHeave<T, 64, 72> delayed(late);
  delayed = DelayedHeave<T, 64, 72>(late);
  // Bounded: with |a − g| ≤ saturation (50 m/s²) the estimate cannot exceed the filter's L1
  // gain, a few times 1/ωc², times the input; the table's lowest cutoff is 0.0044 rad/s, and
  // the higher order's largest L1 gain is 2.0e4 s² (SciPy impulse responses of every table
  // point at ωp = 0.25 rad/s), so 5e7 m is beyond any bounded response and only a runaway
  // reaches it.
  const T bound = T(5e7);
  auto check = [&](const AdaptiveOutput<T>& out) {
    if (!std::isfinite(out.heave_m) || !std::isfinite(out.heave_rate_m_s) || std::fabs(out.heave_m) > bound) __builtin_trap();
    const DelayedOutput<T> then = delayed.step(filter, out);
    if (!std::isfinite(then.heave_m) || std::fabs(then.heave_m) > bound) __builtin_trap();
  };
  while (in.more()) {
    switch (in.byte() % 4) {
      case 0: check(filter.step(T(in.value<double>()))); break;
      case 1: check(filter.step(T(9.80665) + T(in.value<std::int16_t>()) / T(1000))); break;
      case 2: {
        const T x = T(9.80665) + T(in.value<std::int8_t>()) / T(10);
        const std::size_t n = 1 + std::size_t(in.byte()) * 12;  // up to 3061 samples: long enough to trip the stuck detector
        for (std::size_t i = 0; i < n; ++i) check(filter.step(x));
        break;
      }
      default:
        if (in.byte() == 0xff) filter.reset(), delayed.reset();
        break;
    }
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader in{data, size};
  if (in.byte() % 2) exercise<double>(in);
  else exercise<float>(in);
  return 0;
}
