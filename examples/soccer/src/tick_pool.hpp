#pragma once
// Internal to run_match: runs one per-robot step of a tick on the calling thread plus `workers`
// extra threads, and returns when every index is done. The indices are handed out dynamically;
// which thread runs which robot does not matter, because step i touches only robot i's state
// (its perception model, agent, command and head target) and reads the world, which does not
// change during the step — so results are bit-identical to the sequential loop.
// Waiting spins for up to kSpinMicroseconds and then blocks (std::atomic wait / notify). The
// spin covers the serial part of a tick (radio, events, record, world step: a few µs), so in a
// running match no thread sleeps and wakes through the kernel between ticks (a futex wake costs
// 5–50 µs on a VM, more than a whole non-cognition tick of one robot); an idle pool (after the
// match, or while the caller does something long) blocks and costs nothing. An exception in a
// step is rethrown by run() (the first one).
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace tacit::soccer::detail {

class TickPool {
 public:
  /// `step` is called as step(i) for i in [0, n) by run(); it must stay valid while the pool
  /// lives.
  TickPool(int workers, const std::function<void(std::size_t)>& step) : step_(step) {
    for (int w = 0; w < workers; ++w) threads_.emplace_back([this] { loop(); });
  }
  TickPool(const TickPool&) = delete;
  TickPool& operator=(const TickPool&) = delete;
  ~TickPool() {
    stop_.store(true, std::memory_order_release);
    generation_.fetch_add(1, std::memory_order_acq_rel);
    generation_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

  void run(std::size_t n) {
    n_ = n;
    next_.store(0, std::memory_order_relaxed);
    remaining_.store(static_cast<int>(threads_.size()), std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_acq_rel);
    generation_.notify_all();
    work();
    Spinner spin;
    for (int r = remaining_.load(std::memory_order_acquire); r != 0;
         r = remaining_.load(std::memory_order_acquire)) {
      if (spin()) continue;
      remaining_.wait(r, std::memory_order_acquire);
    }
    if (error_) {
      std::exception_ptr e = error_;
      error_ = nullptr;
      std::rethrow_exception(e);
    }
  }

 private:
  static constexpr int kSpinMicroseconds = 200;

  /// spin() is true while the caller should keep spinning: for kSpinMicroseconds from the 64th
  /// call, the first time the clock is read (63 pause hints before it: a few microseconds at
  /// most). A pause hint between calls; every 64 calls the clock is read and the thread
  /// yields, so on an oversubscribed machine a spinning thread gives its core to one that has
  /// work (without the yield, 2 agent threads under a load of 4 ran 3.4x slower than 1).
  class Spinner {
   public:
    bool operator()() {
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
      if ((++calls_ & 63u) != 0) return true;
      std::this_thread::yield();
      const auto now = std::chrono::steady_clock::now();
      if (calls_ == 64) start_ = now;
      return now - start_ < std::chrono::microseconds(kSpinMicroseconds);
    }

   private:
    std::uint32_t calls_ = 0;
    std::chrono::steady_clock::time_point start_;
  };

  void work() {
    for (;;) {
      const std::size_t i = next_.fetch_add(1, std::memory_order_relaxed);
      if (i >= n_) return;
      try {
        step_(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex_);
        if (!error_) error_ = std::current_exception();
      }
    }
  }

  void loop() {
    std::uint64_t seen = 0;
    for (;;) {
      Spinner spin;
      std::uint64_t g = generation_.load(std::memory_order_acquire);
      while (g == seen) {
        if (spin()) {
          g = generation_.load(std::memory_order_acquire);
          continue;
        }
        generation_.wait(seen, std::memory_order_acquire);
        g = generation_.load(std::memory_order_acquire);
      }
      seen = g;
      if (stop_.load(std::memory_order_acquire)) return;
      work();
      if (remaining_.fetch_sub(1, std::memory_order_acq_rel) == 1) remaining_.notify_one();
    }
  }

  const std::function<void(std::size_t)>& step_;
  std::vector<std::thread> threads_;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<std::size_t> next_{0};
  std::atomic<int> remaining_{0};
  std::atomic<bool> stop_{false};
  std::size_t n_ = 0;
  std::mutex error_mutex_;
  std::exception_ptr error_;
};

}  // namespace tacit::soccer::detail
