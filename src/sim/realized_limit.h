#pragma once
// The causal limit realized on one record. The limit (limit/wiener.h) is an expectation: the
// least mean-square error of any causal linear estimator, over all records of a sea. Over one
// 300-s window the optimal estimator's own error varies from record to record (a narrow-band
// error has some 20 degrees of freedom there: about ±6 % between seeds of constant-bias), and a
// good filter's error moves with it, since both meet the same waves. This runs the optimal
// estimator itself on the record, so that a filter can be compared with what the optimum did
// on the same waves, not only with what it does on average.
//
// The estimator is the limit's own check, the causal FIR Wiener filter with its bias
// constraint (0.5–2 % above the factorization), solved at the rate fs/m nearest rate_hz for
// an integer m. Its input is the record's acceleration (gravity removed) averaged over blocks
// of m samples: white noise of per-sample variance σn²·fs becomes σn²·fs/m, the variance the
// FIR assumes at its rate, and the wave is the one at the block's centre to second order (the
// box's gain at 3 rad/s and 20 Hz is 0.9991). So the estimate of block j is compared with the
// true heave at its centre: it has used the block's later half, m/2 samples it would not have
// had at the centre, a look-ahead of 20 ms at 20 Hz that flatters it by some 0.3 % (the
// delayed limit falls 0.86 % for 62.5 ms on constant-bias's sea). Compared at the block's end
// instead, it would carry the box's 20-ms delay: 1.3 cm on a 3-m, 10-s wave.
//
// On a measured record (replay) the FIR is the optimum for the model the limit assumes: the
// reference's spectrum and σn². Its error there far above its expected one says the record
// holds an error the model lacks (the sensors against the reference: 6.6× on flume 4101_2,
// where the filters do better than it), and the limit is then no yardstick for that record.
#include <cstddef>
#include <string>
#include <vector>

#include "limit/wiener.h"

namespace heavekit::sim {

struct RealizedLimitOptions {
  double rate_hz = 20.0;  // the FIR's rate, as fs/m for the nearest integer m ≥ 1 (fs itself below it)
  int taps = 5000;        // its length: 250 s at 20 Hz (+1.6 % over the limit on constant-bias, taken off: below),
                          // or what the window's start leaves before it
  std::string validate() const;  // empty when valid, else names the field and value
};

// The limit realized is taken as rms_m × limit_rms_m / expected_rms_m: the FIR's excess over
// the optimum, in expectation, taken off its realization.
struct RealizedLimit {
  double rms_m = 0.0;           // the FIR's error over the scored window (NaN if none)
  double expected_rms_m = 0.0;  // the same FIR's expected error (its correlations; the scale floor in)
  double limit_rms_m = 0.0;     // the causal limit on the FIR's grid (the factorization)
  double realized_limit_m() const { return rms_m * limit_rms_m / expected_rms_m; }
  double rate_hz = 0.0;         // the FIR's rate
  std::size_t block_samples = 0;
  int taps = 0;
  double begin_s = 0.0, end_s = 0.0;  // the window scored: the one asked for, from where the FIR has its history
  std::vector<double> estimate_m;     // the FIR's heave, one per block (valid from block taps − 1)
};

// `limit`: the sea and sensor of the record (its grid and FIR settings are set here);
// `motion_m_s2`: the accelerometer less gravity; `heave_m`: the true heave, same rate (a
// measured reference: remove_reference_mean, its mean over the scored blocks taken off, as
// the filters' scores do). Throws std::invalid_argument naming the field for bad options or
// mismatched records, and std::runtime_error if the limit's FIR cannot be solved.
RealizedLimit realized_limit(limit::LimitOptions limit, const std::vector<double>& motion_m_s2, const std::vector<double>& heave_m,
                             double sample_rate_hz, double begin_s, double end_s, const RealizedLimitOptions& options = {},
                             bool remove_reference_mean = false);

// The same FIR's estimate scored against another heave record of the same rate over
// [begin_s, end_s) (what replay calls the offline smoother, say): RMS, NaN if no block is in it.
double realized_rms_against(const RealizedLimit& r, const std::vector<double>& heave_m, double sample_rate_hz, double begin_s,
                            double end_s, bool remove_reference_mean = false);

}  // namespace heavekit::sim
