#pragma once
// The sweeps' small shared tools: a deterministic parallel loop (each index is one task;
// which thread runs it does not change the result) and the median of their figures.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <mutex>
#include <thread>
#include <vector>

namespace heavekit::sweep {

// Runs task(i) for i in [0, count) on `jobs` threads (the caller's among them).
template <class Task>
void parallel_for(std::size_t count, int jobs, Task task) {
  std::atomic<std::size_t> next{0};
  auto worker = [&]() {
    for (std::size_t i = next++; i < count; i = next++) task(i);
  };
  jobs = std::max(1, std::min<int>(jobs, static_cast<int>(count)));
  std::vector<std::thread> threads;
  for (int t = 1; t < jobs; ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace heavekit::sweep
