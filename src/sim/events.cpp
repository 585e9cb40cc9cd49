#include "sim/events.h"

#include <algorithm>
#include <cmath>

namespace heavekit::sim {

std::vector<Event> events_of(const Scenario& s) {
  std::vector<Event> events{{"power_on", 0.0, 0.0, 0.0}};
  for (const BiasStep& b : s.imu.bias_steps)
    if (b.t_s < s.duration_s) events.push_back({"bias_step", b.t_s, b.delta_m_s2, b.t_s});
  for (const SeaStateChange& c : s.changes)
    if (c.start_s < s.duration_s) events.push_back({"sea_state_change", c.start_s, 0.0, c.start_s + c.duration_s});
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.t_s < b.t_s; });
  return events;
}

namespace {

// Prefix sums of e² and the errors themselves, for windowed RMS in O(1).
struct Errors {
  std::vector<double> e, prefix;
  double rate = 1.0;
  Errors(const std::vector<double>& estimate, const std::vector<double>& reference, double rate_hz, bool remove_mean)
      : rate(rate_hz) {
    const std::size_t n = std::min(estimate.size(), reference.size());
    double mean = 0.0;
    if (remove_mean)
      for (std::size_t k = 0; k < n; ++k) mean += reference[k] / static_cast<double>(n);
    e.resize(n);
    prefix.assign(n + 1, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      e[k] = estimate[k] - (reference[k] - mean);
      prefix[k + 1] = prefix[k] + e[k] * e[k];
    }
  }
  std::size_t index(double t_s) const {
    const double k = std::round(t_s * rate);
    return k <= 0.0 ? 0 : std::min(e.size(), static_cast<std::size_t>(k));
  }
  double rms(double from_s, double to_s) const {
    const std::size_t a = index(from_s), b = index(to_s);
    return b > a ? std::sqrt((prefix[b] - prefix[a]) / static_cast<double>(b - a)) : NAN;
  }
  double duration_s() const { return static_cast<double>(e.size()) / rate; }
};

}  // namespace

std::vector<EventScore> score_events(const std::vector<double>& estimate, const std::vector<double>& reference, double rate,
                                     const std::vector<Event>& events, bool remove_reference_mean) {
  const Errors errors(estimate, reference, rate, remove_reference_mean);
  const double end = errors.duration_s();
  std::vector<EventScore> scores;
  for (std::size_t i = 0; i < events.size(); ++i) {
    EventScore s;
    s.event = events[i];
    const double t0 = events[i].t_s, t1 = i + 1 < events.size() ? std::min(events[i + 1].t_s, end) : end;
    if (!(t1 > t0)) continue;
    for (std::size_t k = errors.index(t0); k < errors.index(t1); ++k) s.peak_error_m = std::max(s.peak_error_m, std::fabs(errors.e[k]));
    s.rms_first_60s_m = errors.rms(t0, std::min(t0 + 60.0, t1));
    s.reference_rms_m = errors.rms(std::max(std::max(events[i].end_s, t0), t1 - 300.0), t1);
    // Scan the 60-s windows backwards, one second apart: the last one out of spec ends the wait.
    s.time_to_spec_s = 0.0;
    const double threshold = 2.0 * s.reference_rms_m;
    for (double start = std::floor(t1 - 60.0 - t0); start >= 0.0; start -= 1.0)
      if (!(errors.rms(t0 + start, t0 + start + 60.0) <= threshold)) {
        s.time_to_spec_s = start + 1.0;
        break;
      }
    if (t1 - t0 < 60.0 || s.time_to_spec_s > t1 - t0 - 60.0) s.time_to_spec_s = NAN;
    scores.push_back(s);
  }
  return scores;
}

Window fixed_window(const std::vector<Event>& events, double duration_s) {
  double last = 0.0;
  for (const Event& e : events) last = std::max(last, std::max(e.t_s, e.end_s));
  Window w{last + 900.0, duration_s};
  if (w.end_s - w.begin_s < 300.0) w.begin_s = duration_s * 2.0 / 3.0;
  return w;
}

double rms_over(const std::vector<double>& estimate, const std::vector<double>& reference, double rate, const Window& window,
                bool remove_reference_mean) {
  return Errors(estimate, reference, rate, remove_reference_mean).rms(window.begin_s, window.end_s);
}

double rms_over_produced(const std::vector<double>& estimate, const std::vector<double>& reference, double rate, const Window& window,
                         bool remove_reference_mean) {
  std::size_t produced = estimate.size();
  while (produced > 0 && std::isnan(estimate[produced - 1])) --produced;
  Window same = window;
  same.end_s = std::min(window.end_s, static_cast<double>(produced) / rate);
  return same.end_s > same.begin_s ? rms_over(estimate, reference, rate, same, remove_reference_mean) : NAN;
}

double within_spec_share_over(const std::vector<double>& estimate, const std::vector<double>& reference, double rate,
                              const Window& window, bool remove_reference_mean) {
  const Errors errors(estimate, reference, rate, remove_reference_mean);
  const std::size_t a = errors.index(window.begin_s), b = errors.index(window.end_s);
  if (b <= a) return NAN;
  double mean = 0.0, square = 0.0;
  for (std::size_t k = a; k < b; ++k) mean += reference[k] / static_cast<double>(b - a);
  for (std::size_t k = a; k < b; ++k) square += (reference[k] - mean) * (reference[k] - mean);
  const double tolerance = std::max(0.05, 0.05 * std::sqrt(2.0 * square / static_cast<double>(b - a)));
  std::size_t within = 0;
  for (std::size_t k = a; k < b; ++k) within += std::fabs(errors.e[k]) <= tolerance;
  return static_cast<double>(within) / static_cast<double>(b - a);
}

}  // namespace heavekit::sim
