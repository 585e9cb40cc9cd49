#pragma once
// What a crane meets outside the settled state, scored: each power-on, bias step and sea-state
// change of a record, and how each filter's error behaves after it.
//
// For an event at t0, with the next event (or the record's end) at t1:
//   peak_error_m     max |e| over [t0, t1)
//   rms_first_60s_m  RMS of e over [t0, t0 + 60 s)
//   reference_rms_m  the filter's RMS over a fixed window: the 300 s before t1 (clipped to
//                    the event's own span)
//   time_to_spec_s   the least τ such that every 60-s RMS of e starting in [t0 + τ, t1 − 60 s]
//                    is within 2 × reference_rms_m (NaN when none is)
// A sea-state change's settled reference starts only after the change has ended.
#include <string>
#include <vector>

#include "sim/scenario.h"

namespace heavekit::sim {

struct Event {
  std::string kind;   // "power_on", "bias_step", "sea_state_change"
  double t_s = 0.0;
  double size = 0.0;  // the step [m/s²] for a bias step; 0 otherwise
  double end_s = 0.0; // when a sea-state change ends (= t_s otherwise)
};

// The scenario's events in time order: power-on at 0, its IMU's bias steps, its sea changes.
std::vector<Event> events_of(const Scenario& s);

struct EventScore {
  Event event;
  double peak_error_m = 0.0, rms_first_60s_m = 0.0, reference_rms_m = 0.0, time_to_spec_s = 0.0;
};

// e = estimate − (reference − its mean when remove_reference_mean), sample by sample.
std::vector<EventScore> score_events(const std::vector<double>& estimate_m, const std::vector<double>& reference_m,
                                     double sample_rate_hz, const std::vector<Event>& events, bool remove_reference_mean);

// One window for every filter, so that a filter calling itself settled early cannot flatter
// itself: from 900 s after the last event (the end of a sea change) to the record's end; the
// record's last third when that leaves less than 300 s.
struct Window {
  double begin_s = 0.0, end_s = 0.0;
};
Window fixed_window(const std::vector<Event>& events, double duration_s);

// RMS of e over the window.
double rms_over(const std::vector<double>& estimate_m, const std::vector<double>& reference_m, double sample_rate_hz,
                const Window& window, bool remove_reference_mean);
// The same, the window cut where the estimate ends (a delayed output's last D, NaN: not
// produced yet), so that outputs with their own settling compare on the same instants; NaN
// when nothing of the window is left.
double rms_over_produced(const std::vector<double>& estimate_m, const std::vector<double>& reference_m, double sample_rate_hz,
                         const Window& window, bool remove_reference_mean);
// The share of the window's samples with |e| within max(5 cm, 5 % of the reference amplitude
// √2·std over the window): the specification `Score::within_spec_share` reads from the
// filter's own settled point, here on the same instants for every filter. NaN for an empty
// window.
double within_spec_share_over(const std::vector<double>& estimate_m, const std::vector<double>& reference_m,
                              double sample_rate_hz, const Window& window, bool remove_reference_mean);

}  // namespace heavekit::sim
