// Fault injection over 24 simulated hours at 100 Hz: NaN and Inf bursts, a stuck sensor,
// spikes, saturation, dropouts of 1 s and 60 s, sample-time jitter, a calm sea jumping to
// Hs = 8 m, and a bias jump of 0.1 m/s², each an hour or more apart so that every recovery
// is measured on its own. The figures are printed (WARN) and recorded in docs/hardening.md.
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <random>

#include "../tables/heave_tables.hpp"
#include "heavekit/runtime/adaptive_heave_filter.h"
#include "sim/scenario.h"

using namespace heavekit;

namespace {

constexpr double kRate = 100.0, kG = 9.80665;
constexpr double kRail = 4.0 * kG;  // the sensor's range: ±4 g

struct Fault {
  const char* name;
  double start_s, end_s;
  unsigned expected_status;  // bits the status must raise during the fault (0: none expected)
};

const Fault faults[] = {
    {"NaN burst, 10 s", 7200, 7210, runtime::heave_sample_rejected | runtime::heave_gap},
    {"Inf burst, 1 s", 10800, 10801, runtime::heave_sample_rejected},
    {"stuck sensor, 30 s", 14400, 14430, runtime::heave_sensor_stuck},
    {"spikes of +20 m/s², 20 in 60 s", 18000, 18060, runtime::heave_spike},
    {"saturation at +4 g, 10 s", 21600, 21610, runtime::heave_saturated},
    {"dropout, 1 s", 25200, 25201, runtime::heave_sample_rejected},
    {"dropout, 60 s", 28800, 28860, runtime::heave_sample_rejected | runtime::heave_gap},
    {"sample-time jitter ±2 ms, 1 h", 32400, 36000, 0},
    {"calm sea jumps to Hs 8 m", 57600, 57610, 0},
    {"bias jump +0.1 m/s²", 72000, 72060, runtime::heave_bias_step},
};

sim::Scenario long_record() {
  sim::Scenario s = sim::scenario("paper-table1");
  s.name = "fault-injection";
  s.sea.systems[0] = {4.0, sea::omega_p_from_period(9.0), 3.3};
  s.omega_min_rad_s = 0.2;
  s.omega_max_rad_s = 3.0;
  s.duration_s = 86400.0;
  s.components = 120;
  sea::SeaSpectrum calm, storm;
  calm.systems[0] = {0.3, sea::omega_p_from_period(6.0), 3.3};
  storm.systems[0] = {8.0, sea::omega_p_from_period(12.0), 3.3};
  s.changes = {{calm, 50400.0, 120.0}, {storm, 57600.0, 10.0}};
  return s;
}

std::vector<double> inject(const sim::Trial& t) {
  std::vector<double> a = t.accelerometer_m_s2;
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> jitter(-0.002, 0.002);
  auto at = [](double s) { return static_cast<std::size_t>(s * kRate); };
  for (std::size_t k = at(7200); k < at(7210); ++k) a[k] = std::nan("");
  for (std::size_t k = at(10800); k < at(10801); ++k) a[k] = (k % 2 ? 1.0 : -1.0) * INFINITY;
  for (std::size_t k = at(14400); k < at(14430); ++k) a[k] = a[at(14400)];
  for (int i = 0; i < 20; ++i) a[at(18000 + 3.0 * i)] += 20.0;
  for (std::size_t k = at(21600); k < at(21610); ++k) a[k] = kRail;
  for (std::size_t k = at(25200); k < at(25201); ++k) a[k] = std::nan("");
  for (std::size_t k = at(28800); k < at(28860); ++k) a[k] = std::nan("");
  const auto& acc = t.truth.acceleration_m_s2;
  for (std::size_t k = at(32400); k < at(36000); ++k) a[k] += jitter(rng) * (acc[k + 1] - acc[k - 1]) * kRate / 2.0;
  for (std::size_t k = at(72000); k < a.size(); ++k) a[k] += 0.1;
  for (double& x : a)
    if (std::isfinite(x)) x = std::fmin(std::fmax(x, -kRail), kRail);  // the sensor's range
  return a;
}

template <class T>
struct Run {
  std::vector<double> heave;
  std::vector<unsigned> status;
  std::vector<float> omega_p;
};

template <class T>
Run<T> run(const std::vector<double>& a) {
  runtime::AdaptiveOptions<T> o;
  o.sigma2 = T(1.08e-6);
  o.saturation_m_s2 = T(kRail - kG - 1.0);  // the rail, less a margin, as |a − g|
  auto filter = std::make_unique<runtime::AdaptiveHeaveFilter<T>>(runtime::view_of<tables::Table>(), o);
  Run<T> r;
  r.heave.reserve(a.size());
  r.status.reserve(a.size());
  r.omega_p.reserve(a.size());
  for (double x : a) {
    const auto out = filter->step(T(x));
    r.heave.push_back(double(out.heave_m));
    r.status.push_back(out.status);
    r.omega_p.push_back(float(filter->omega_p_rad_s()));
  }
  return r;
}

double rms(const std::vector<double>& e, const std::vector<double>& truth, double from_s, double to_s) {
  const auto b = std::size_t(from_s * kRate), end = std::min(std::size_t(to_s * kRate), e.size());
  double sum = 0.0;
  for (std::size_t k = b; k < end; ++k) sum += (e[k] - truth[k]) * (e[k] - truth[k]);
  return std::sqrt(sum / double(end - b));
}

double worst(const std::vector<double>& e, const std::vector<double>& truth, double from_s, double to_s) {
  double w = 0.0;
  for (std::size_t k = std::size_t(from_s * kRate); k < std::min(std::size_t(to_s * kRate), e.size()); ++k)
    w = std::max(w, std::fabs(e[k] - truth[k]));
  return w;
}

}  // namespace

TEST_CASE("24 hours of faults: never NaN, never unbounded, each fault flagged, each recovery timed") {
  const sim::Scenario s = long_record();
  const sim::Trial trial = sim::run_trial(s);
  const std::vector<double> a = inject(trial);
  const auto& truth = trial.truth.heave_m;
  const Run<double> d = run<double>(a);

  double largest = 0.0;
  for (double x : truth) largest = std::max(largest, std::fabs(x));
  bool finite = true;
  double biggest = 0.0;
  for (std::size_t k = 0; k < d.heave.size(); ++k) {
    finite = finite && std::isfinite(d.heave[k]);
    if (k > std::size_t(1800 * kRate)) biggest = std::max(biggest, std::fabs(d.heave[k]));
  }
  CHECK(finite);
  // Bounded: the bias jump's transient is the largest excursion (docs/hardening.md).
  WARN("largest |heave estimate| after the first 30 min: " << biggest << " m; largest true heave " << largest << " m");
  CHECK(biggest < 5.0 * largest);

  // A bias step is detected where there is one, within seconds, and nowhere else: not
  // through the gaps, spikes, saturation and jitter, nor when the calm sea jumps to Hs 8 m
  // within 10 s (transient_correction.h, bias_step_detector.h).
  double first_step_flag = -1.0, false_step_flag = -1.0;
  for (std::size_t k = 0; k < d.status.size(); ++k) {
    if (!(d.status[k] & runtime::heave_bias_step)) continue;
    const double t = double(k) / kRate;
    if (t < 72000.0 && false_step_flag < 0.0) false_step_flag = t;
    if (t >= 72000.0 && first_step_flag < 0.0) first_step_flag = t;
  }
  WARN("bias step flagged " << first_step_flag - 72000.0 << " s after the jump; first false flag at " << false_step_flag << " s");
  CHECK(false_step_flag < 0.0);
  CHECK(first_step_flag >= 72000.0);
  CHECK(first_step_flag < 72003.0);

  for (std::size_t i = 0; i < std::size(faults); ++i) {
    const Fault& f = faults[i];
    const double horizon = i + 1 < std::size(faults) ? std::min(f.end_s + 3600, faults[i + 1].start_s - 60) : f.end_s + 3600;
    INFO(f.name);
    unsigned seen = 0;
    for (std::size_t k = std::size_t(f.start_s * kRate); k < std::size_t(f.end_s * kRate); ++k) seen |= d.status[k];
    CHECK((seen & f.expected_status) == f.expected_status);
    const double baseline = rms(d.heave, truth, f.start_s - 1800, f.start_s - 60);
    const double after_level = rms(d.heave, truth, f.end_s + 2400, f.end_s + 3000);
    // Re-converged: from then on, every 60 s window's RMS error is within twice the level
    // before the fault (or after it, for a sea that changed) plus 2 cm.
    const double threshold = 2.0 * std::max(baseline, after_level) + 0.02;
    double recovered = 0.0;
    for (double t = f.start_s; t < horizon - 60; t += 10)
      if (rms(d.heave, truth, t, t + 60) > threshold) recovered = std::max(0.0, t + 60 - f.end_s);
    const double during = worst(d.heave, truth, f.start_s, f.end_s), after = worst(d.heave, truth, f.end_s, f.end_s + 600);
    // After a gap, the status says `recovering` for as long as the error takes to re-converge.
    double flagged = 0.0;
    for (std::size_t k = std::size_t(f.end_s * kRate); k < std::size_t(horizon * kRate); ++k)
      if (d.status[k] & (runtime::heave_recovering | runtime::heave_settling)) flagged = double(k) / kRate - f.end_s;
    if (f.expected_status & runtime::heave_sample_rejected) CHECK(recovered <= flagged + 60.0);
    double first_drift = -1.0;
    for (std::size_t k = std::size_t(f.start_s * kRate); k < std::size_t(horizon * kRate) && first_drift < 0.0; ++k)
      if (d.status[k] & runtime::heave_drift) first_drift = double(k) / kRate - f.start_s;
    WARN(f.name << ": drift flagged " << first_drift << " s after the start");
    WARN(f.name << ": baseline RMS " << baseline << " m, worst during " << during << " m, worst in the 600 s after " << after
                << " m, re-converged " << recovered << " s after the end (flagged for " << flagged << " s), status bits seen " << seen);
    CHECK(recovered < 900.0);
  }
  // The same faulted record in float: finite throughout, and within a centimetre of double.
  const Run<float> f = run<float>(a);
  bool float_finite = true;
  double float_gap = 0.0;
  for (std::size_t k = 0; k < f.heave.size(); ++k) {
    float_finite = float_finite && std::isfinite(f.heave[k]);
    float_gap = std::max(float_gap, std::fabs(f.heave[k] - d.heave[k]));
  }
  WARN("float on the faulted record: largest difference from double " << 1000 * float_gap << " mm");
  CHECK(float_finite);
  CHECK(float_gap < 0.01);
  // The calm-to-storm jump: the sea-state estimate reaches the storm's ωp.
  const auto storm = sim::heave_truth(s.changes[1].to, s.vessel, s.band_low_rad_s(), s.band_high_rad_s());
  double reached = -1.0;
  for (std::size_t k = std::size_t(57610 * kRate); k < std::size_t(72000 * kRate); k += 100)
    if (std::fabs(d.omega_p[k] / storm.omega_p_rad_s - 1.0) > 0.1) reached = double(k) / kRate - 57610;
  WARN("after the jump to Hs 8 m, ωp is within 10 % of the storm's " << storm.omega_p_rad_s << " rad/s from " << reached
                                                                      << " s on");
  CHECK(reached < 1800.0);
}

TEST_CASE("float over 24 hours: no drift, no limit cycle - the error statistics of the first and last hours agree") {
  sim::Scenario s = long_record();
  s.changes.clear();
  s.seed = 5;
  const sim::Trial trial = sim::run_trial(s);
  const Run<float> f = run<float>(trial.accelerometer_m_s2);
  const Run<double> d = run<double>(trial.accelerometer_m_s2);
  const auto& truth = trial.truth.heave_m;
  const double first = rms(f.heave, truth, 3600, 7200), last = rms(f.heave, truth, 82800, 86400);
  const double drift_first = rms(f.heave, d.heave, 3600, 7200), drift_last = rms(f.heave, d.heave, 82800, 86400);
  WARN("float, 24 h: RMS error hour 2 " << first << " m, hour 24 " << last << " m; float against double " << 1000 * drift_first
                                         << " mm, then " << 1000 * drift_last << " mm");
  CHECK(last == Approx(first).epsilon(0.3));
  CHECK(drift_last < 1e-3);
  CHECK(drift_last < 3.0 * drift_first + 1e-4);
  bool finite = true;
  for (double x : f.heave) finite = finite && std::isfinite(x);
  CHECK(finite);
}
