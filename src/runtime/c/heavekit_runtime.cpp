// The C interface (heavekit_runtime.h) over the C++ runtime. Compiled by the user with the
// generated table headers it is to carry:
//   HEAVEKIT_TABLE_HEADER         the four-family header, or a controller's slice of it
//                                 (default "heave_tables.hpp")
//   HEAVEKIT_HIGHER_ORDER_HEADER  the higher order's header, if the build carries it
// Builds with -fno-exceptions -fno-rtti; no heap, no static constructors.
#include "heavekit_runtime.h"

#include <cmath>
#include <new>
#include <type_traits>

#include "heavekit/runtime/adaptive_heave_filter.h"
#include "heavekit/runtime/delayed_heave.h"

#ifndef HEAVEKIT_TABLE_HEADER
#define HEAVEKIT_TABLE_HEADER "heave_tables.hpp"
#endif
#include HEAVEKIT_TABLE_HEADER
#ifdef HEAVEKIT_HIGHER_ORDER_HEADER
#include HEAVEKIT_HIGHER_ORDER_HEADER
#endif

namespace {

using namespace heavekit::runtime;
using Real = heavekit_real;
constexpr std::size_t fft_size = HEAVEKIT_C_FFT_SIZE;
constexpr std::size_t delay_samples = HEAVEKIT_C_DELAY_SAMPLES;
using Filter = AdaptiveHeaveFilter<Real, fft_size, HEAVEKIT_C_POWER_ON_MODELS>;
struct NoDelayedOutput {  // HEAVEKIT_C_DELAY_SAMPLES 0: the delayed output is not built in
  explicit NoDelayedOutput(const DelayedOptions<Real>&) noexcept {}
  void reset() noexcept {}
  template <class AnyFilter>
  DelayedOutput<Real> step(const AnyFilter&, const AdaptiveOutput<Real>&) noexcept {
    return {Real(0), 0u};
  }
};
using DelayedBuilt = DelayedHeave<Real, 384, (delay_samples ? delay_samples : 8)>;
using Delayed = std::conditional_t<delay_samples != 0, DelayedBuilt, NoDelayedOutput>;

struct Impl {
  // The filter keeps a copy of the view; the higher order's part is pointed at, so it lives here.
  HigherOrderTableView higher_order;
  Filter filter;
  Delayed delayed;
  bool delayed_on;
  unsigned status;
  Impl(const DesignTableView& view, const HigherOrderTableView* ho, const AdaptiveOptions<Real>& o,
       const DelayedOptions<Real>& d, bool delayed_on_) noexcept
      : higher_order(ho ? *ho : HigherOrderTableView{}),
        filter(with(view, ho ? &higher_order : nullptr), o),
        delayed(d),
        delayed_on(delayed_on_),
        status(heave_settling) {}
  static DesignTableView with(DesignTableView view, const HigherOrderTableView* ho) noexcept {
    view.higher_order = ho;
    return view;
  }
};

static_assert(sizeof(Impl) <= HEAVEKIT_FILTER_BYTES, "HEAVEKIT_FILTER_BYTES is too small for this build");
static_assert(alignof(Impl) <= alignof(heavekit_filter), "heavekit_filter is not aligned enough");
static_assert(std::is_trivially_destructible_v<Impl>, "re-init builds over the old object without destroying it");
static_assert(HEAVEKIT_STATUS_SETTLING == heave_settling && HEAVEKIT_STATUS_CALM_SEA == heave_calm_sea &&
                  HEAVEKIT_STATUS_OUT_OF_TABLE == heave_out_of_table &&
                  HEAVEKIT_STATUS_SAMPLE_REJECTED == heave_sample_rejected && HEAVEKIT_STATUS_GAP == heave_gap &&
                  HEAVEKIT_STATUS_DESIGN_REFUSED == heave_design_refused &&
                  HEAVEKIT_STATUS_SENSOR_STUCK == heave_sensor_stuck && HEAVEKIT_STATUS_SPIKE == heave_spike &&
                  HEAVEKIT_STATUS_SATURATED == heave_saturated && HEAVEKIT_STATUS_RECOVERING == heave_recovering &&
                  HEAVEKIT_STATUS_DRIFT == heave_drift && HEAVEKIT_STATUS_REDESIGNING == heave_redesigning &&
                  HEAVEKIT_STATUS_BIAS_STEP == heave_bias_step,
              "the C status bits differ from HeaveStatus");
static_assert(int(HEAVEKIT_POLE_ZERO) == int(FilterFamily::pole_zero) &&
                  int(HEAVEKIT_HIGHER_ORDER) == int(FilterFamily::higher_order) &&
                  int(HEAVEKIT_STANDARD) == int(FilterFamily::standard),
              "the C families differ from FilterFamily");

Impl* impl(heavekit_filter* f) noexcept { return std::launder(reinterpret_cast<Impl*>(f->storage.bytes)); }
const Impl* impl(const heavekit_filter* f) noexcept {
  return std::launder(reinterpret_cast<const Impl*>(f->storage.bytes));
}

// The delayed output's reach at this rate, at the estimator's decimation (as it computes it).
Real max_delay(Real sample_rate_hz) noexcept {
  if (!delay_samples) return Real(0);
  const long q = std::lround(sample_rate_hz / SeaStateOptions<Real>{}.analysis_rate_hz);
  return Real(DelayedBuilt::max_delay_s(std::size_t(q < 1 ? 1 : q), double(sample_rate_hz)));
}

}  // namespace

extern "C" {

void heavekit_default_options(heavekit_options* o) {
  if (!o) return;
  const AdaptiveOptions<Real> d{};
  o->sample_rate_hz = d.sample_rate_hz;
  o->gravity_m_s2 = d.gravity_m_s2;
  o->saturation_m_s2 = d.saturation_m_s2;
  o->sigma2_m2_s3 = d.sigma2;
  o->family = HEAVEKIT_POLE_ZERO;
  o->spectral = 0;
  o->transients = 1;
  o->power_on_estimate = 1;
  o->follow_sea_changes = 1;
  o->small_step_watch = 0;
  o->delay_s = Real(0);
  o->delayed_design_units_per_step = 1;
  o->estimator_stages_per_sample = 1;
}

heavekit_result heavekit_init_checked(heavekit_filter* filter, const heavekit_options* o, size_t filter_bytes,
                                      size_t real_bytes, size_t fft, size_t delay) {
  if (!filter || !o) return HEAVEKIT_ERROR_NULL;
  if (filter_bytes != sizeof(heavekit_filter) || real_bytes != sizeof(Real) || fft != fft_size || delay != delay_samples)
    return HEAVEKIT_ERROR_BUILD_MISMATCH;
  if (!(o->sample_rate_hz >= Real(10) && o->sample_rate_hz <= Real(1000))) return HEAVEKIT_ERROR_SAMPLE_RATE;
  if (!(o->sigma2_m2_s3 > Real(0) && std::isfinite(o->sigma2_m2_s3))) return HEAVEKIT_ERROR_SIGMA2;
  if (!(o->delay_s >= Real(0)) || (o->delay_s > Real(0) && !delay_samples)) return HEAVEKIT_ERROR_DELAY;
  HigherOrderTableView higher_order{};
  bool with_higher_order = false;
  switch (o->family) {
    case HEAVEKIT_STANDARD:
    case HEAVEKIT_LEAD_LAG:
    case HEAVEKIT_ZERO_DISPLACEMENT:
    case HEAVEKIT_POLE_ZERO: break;
    case HEAVEKIT_HIGHER_ORDER:
#ifdef HEAVEKIT_HIGHER_ORDER_HEADER
      higher_order = view_of_higher_order<heavekit::tables::higher_order::Table>();
      with_higher_order = true;
      break;
#else
      return HEAVEKIT_ERROR_FAMILY;
#endif
    default: return HEAVEKIT_ERROR_FAMILY;
  }
  AdaptiveOptions<Real> a;
  a.sample_rate_hz = o->sample_rate_hz;
  a.gravity_m_s2 = o->gravity_m_s2;
  a.saturation_m_s2 = o->saturation_m_s2;
  a.sigma2 = o->sigma2_m2_s3;
  a.family = static_cast<FilterFamily>(o->family);
  a.spectral = o->spectral != 0;
  a.transients.enabled = o->transients != 0;
  a.bias_steps.enabled = o->transients != 0;
  a.power_on_estimate = o->power_on_estimate != 0;
  a.sea.update_stages_per_sample = o->estimator_stages_per_sample;
  if (!o->follow_sea_changes) a.sea.recent_fraction = Real(0);
  a.small_steps.enabled = a.transients.enabled && o->small_step_watch != 0;
  DelayedOptions<Real> d;
  if (o->delay_s > Real(0)) d.delay_s = o->delay_s;
  d.design_units_per_step = o->delayed_design_units_per_step;
  // Trivially destructible (static_assert above): a second init simply builds over the first.
  new (filter->storage.bytes) Impl(view_of<heavekit::tables::Table>(), with_higher_order ? &higher_order : nullptr, a,
                                   d, o->delay_s > Real(0));
  return HEAVEKIT_OK;
}

heavekit_output heavekit_step(heavekit_filter* filter, heavekit_real a_z_m_s2) {
  Impl* p = impl(filter);
  const AdaptiveOutput<Real> now = p->filter.step(a_z_m_s2);
  heavekit_output out{now.heave_m, now.heave_rate_m_s, now.status, Real(0), 0u};
  if (p->delayed_on) {
    const DelayedOutput<Real> late = p->delayed.step(p->filter, now);
    out.delayed_heave_m = late.heave_m;
    out.delayed_status = late.status;
  }
  p->status = now.status;
  return out;
}

void heavekit_reset(heavekit_filter* filter) {
  Impl* p = impl(filter);
  p->filter.reset();
  p->delayed.reset();
  p->status = heave_settling;
}

unsigned heavekit_status(const heavekit_filter* filter) { return impl(filter)->status; }
heavekit_real heavekit_omega_p_rad_s(const heavekit_filter* filter) { return impl(filter)->filter.omega_p_rad_s(); }
heavekit_real heavekit_amplitude_m(const heavekit_filter* filter) { return impl(filter)->filter.amplitude_m(); }
heavekit_real heavekit_max_delay_s(heavekit_real sample_rate_hz) { return max_delay(sample_rate_hz); }
size_t heavekit_filter_used_bytes(void) { return sizeof(Impl); }
const char* heavekit_table_generated_by(void) { return heavekit::tables::generated_by; }

}  // extern "C"
