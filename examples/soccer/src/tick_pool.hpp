#pragma once
// Internal to run_match: runs one per-robot step of a tick on the calling thread plus `workers`
// extra threads, and returns when every index is done. With T threads (the caller is thread 0),
// thread t owns the indices t, t + T, t + 2T, ...: it runs its own, then those of any thread
// that has not started on this run yet (asleep, or its core taken by another process); a
// thread's indices are claimed together with one atomic swap. So a robot runs on the same thread
// tick after tick, and its agent's memory stays in that core's cache and that thread's malloc
// arena. (Handing the indices out one by one from a shared counter moved the robots between the
// threads from tick to tick and cost about 10 % of a 2-thread match; docs/performance.md,
// "Simulator".) Which thread runs which robot does not matter for the result, because step i
// touches only robot i's state (its perception model, agent, command and head target) and reads
// the world, which does not change during the step — so results are bit-identical to the
// sequential loop.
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
    stride_ = static_cast<std::size_t>(workers) + 1;
    slots_ = std::vector<Slot>(stride_);
    threads_.reserve(static_cast<std::size_t>(workers));
    for (int w = 0; w < workers; ++w)
      threads_.emplace_back([this, w] { loop(static_cast<std::size_t>(w) + 1); });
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
    remaining_.store(static_cast<int>(threads_.size()), std::memory_order_relaxed);
    const std::uint64_t g = generation_.fetch_add(1, std::memory_order_acq_rel) + 1;
    generation_.notify_all();
    work(0, g);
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

  /// Thread t's share of run number g: its own indices, then those of any thread that has not
  /// started on run g yet (asleep, or its core taken by another process). A thread's indices
  /// are claimed together, by whoever first swaps g into its slot.
  void work(std::size_t t, std::uint64_t g) {
    for (std::size_t k = 0; k < stride_; ++k) {
      const std::size_t u = (t + k) % stride_;
      std::atomic<std::uint64_t>& slot = slots_[u].run;
      if (slot.load(std::memory_order_relaxed) == g ||
          slot.exchange(g, std::memory_order_acq_rel) == g)
        continue;
      for (std::size_t i = u; i < n_; i += stride_) {
        try {
          step_(i);
        } catch (...) {
          std::lock_guard<std::mutex> lock(error_mutex_);
          if (!error_) error_ = std::current_exception();
        }
      }
    }
  }

  void loop(std::size_t t) {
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
      work(t, g);
      if (remaining_.fetch_sub(1, std::memory_order_acq_rel) == 1) remaining_.notify_one();
    }
  }

  const std::function<void(std::size_t)>& step_;
  std::size_t stride_ = 1;  ///< threads in all: the workers and the caller
  std::vector<std::thread> threads_;
  std::atomic<std::uint64_t> generation_{0};
  /// Per thread: the last run whose indices of that thread were claimed (own cache line).
  struct alignas(64) Slot {
    std::atomic<std::uint64_t> run{0};
  };
  std::vector<Slot> slots_;
  std::atomic<int> remaining_{0};
  std::atomic<bool> stop_{false};
  std::size_t n_ = 0;
  std::mutex error_mutex_;
  std::exception_ptr error_;
};

}  // namespace tacit::soccer::detail
