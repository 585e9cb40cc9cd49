#pragma once
// A one-slot handoff of a re-design between the sample interrupt and a lower-priority
// context (a controller's main loop, or a low-priority task), without a lock:
//
//   sample interrupt            worker
//   idle ─ fills the job ─► requested ─ runs it ─► ready ─ applies it ─► idle
//
// Each side writes the job only in the states it owns (the interrupt in idle and ready, the
// worker in requested), and hands it over with a release store that the other side's
// acquire load pairs with. A byte-sized std::atomic is lock-free on every Cortex-M with
// LDREXB/STREXB (M3 and up) and on the host; the handoff needs only its loads and stores.
#include <atomic>

namespace heavekit::runtime {

class DesignHandoff {
 public:
  enum State : unsigned char { idle, requested, ready };

  DesignHandoff() noexcept = default;
  // Copying a filter copies the state as it is: a worker must not run on either meanwhile.
  DesignHandoff(const DesignHandoff& other) noexcept : state_(other.state()) {}
  DesignHandoff& operator=(const DesignHandoff& other) noexcept {
    state_.store(other.state(), std::memory_order_release);
    return *this;
  }

  State state() const noexcept { return static_cast<State>(state_.load(std::memory_order_acquire)); }
  void set(State s) noexcept { state_.store(s, std::memory_order_release); }

 private:
  std::atomic<unsigned char> state_{idle};
};

}  // namespace heavekit::runtime
