#pragma once
// The Halton low-discrepancy sequence: deterministic, well-spread points in [0, 1), used
// for optimizer starts and off-grid samples (reproducible across runs and machines).
namespace heavekit {

inline double halton(int index, int base) {
  double f = 1.0, r = 0.0;
  for (int i = index; i > 0; i /= base) {
    f /= base;
    r += f * (i % base);
  }
  return r;
}

}  // namespace heavekit
