#pragma once
// Internal to run_match: runs one per-robot step of a tick on the calling thread plus `workers`
// extra threads, and returns when every index is done. With T threads (the caller is thread 0),
// a TickSchedule gives each thread its indices in two lists: the first halves it runs (or whole
// steps, Part::whole), then the second halves (Part::second), each of which waits until its own
// first half is done, on whichever thread. A thread runs its own lists, then those of any thread
// that has not started on this run yet (asleep, or its core taken by another process); a list
// is claimed whole with one atomic swap, and a thread claims every first-half list it can before
// it turns to second halves, so a second half only ever waits for a first half that is running.
// With run(n) every thread t owns the whole steps t, t + T, t + 2T, ...: a robot runs on the same
// thread tick after tick, and its agent's memory stays in that core's cache and that thread's
// malloc arena. (Handing the indices out one by one from a shared counter moved the robots
// between the threads from tick to tick and cost about 10 % of a 2-thread match;
// docs/performance.md, "Round 4".) Split schedules (tick_balance.hpp) keep each robot's second
// half on its own thread and move only first halves. Which thread runs which part does not matter
// for the result, because a step of robot i touches only robot i's state (its perception model,
// agent, command and head target) and reads the world, which does not change during the run —
// so results are bit-identical to the sequential loop.
// Waiting spins for up to kSpinMicroseconds and then blocks (std::atomic wait / notify). The
// spin covers the serial part of a tick (radio, events, record, world step: a few µs), so in a
// running match no thread sleeps and wakes through the kernel between ticks (a futex wake costs
// 5–50 µs on a VM, more than a whole non-cognition tick of one robot); an idle pool (after the
// match, or while the caller does something long) blocks and costs nothing. An exception in a
// step is rethrown by run() (the first one); the second half of a robot whose first half threw is
// skipped.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace tacit::soccer::detail {

/// Which part of a robot's step a call runs.
enum class Part { whole, first, second };

/// Per thread (index 0 = the caller): the indices whose whole step or first half it runs, in
/// order, then the indices whose second half it runs. `first_part` says whether the first lists
/// hold whole steps or first halves. Every index in [0, n) appears once in `first`, and, with
/// first halves, once in `second`.
struct TickSchedule {
  Part first_part = Part::whole;
  std::vector<std::vector<std::size_t>> first;
  std::vector<std::vector<std::size_t>> second;
};

/// The whole steps of n robots over `threads` threads by stride: thread t gets t, t + T, ...
inline TickSchedule stride_schedule(std::size_t n, std::size_t threads) {
  TickSchedule s;
  s.first.resize(threads);
  s.second.resize(threads);
  for (std::size_t i = 0; i < n; ++i) s.first[i % threads].push_back(i);
  return s;
}

class TickPool {
 public:
  /// `step` is called as step(i, part) by run(); it must stay valid while the pool lives.
  TickPool(int workers, const std::function<void(std::size_t, Part)>& step) : step_(step) {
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

  std::size_t threads() const { return stride_; }

  /// The whole steps of indices [0, n) by stride (stride_schedule).
  void run(std::size_t n) {
    if (n != stride_n_) {
      stride_plan_ = stride_schedule(n, stride_);
      stride_n_ = n;
    }
    run(stride_plan_);
  }

  /// One run of `schedule` (it must have threads() lists of each kind and stay valid during the
  /// call).
  void run(const TickSchedule& schedule) {
    schedule_ = &schedule;
    std::size_t n = 0;
    for (const auto& l : schedule.first) n += l.size();
    if (done_size_ < n) {
      first_done_ = std::make_unique<std::atomic<std::uint64_t>[]>(n);
      first_failed_ = std::make_unique<std::atomic<std::uint64_t>[]>(n);
      for (std::size_t i = 0; i < n; ++i) first_done_[i] = first_failed_[i] = 0;
      done_size_ = n;
    }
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
      pause();
      if ((++calls_ & 63u) != 0) return true;
      std::this_thread::yield();
      const auto now = std::chrono::steady_clock::now();
      if (calls_ == 64) start_ = now;
      return now - start_ < std::chrono::microseconds(kSpinMicroseconds);
    }
    static void pause() {
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    }

   private:
    std::uint32_t calls_ = 0;
    std::chrono::steady_clock::time_point start_;
  };

  void call(std::size_t i, Part part) {
    try {
      step_(i, part);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex_);
      if (!error_) error_ = std::current_exception();
      throw;
    }
  }

  /// Thread t's share of run number g: its own lists, then those of any thread that has not
  /// started on them yet; all first lists before any second list.
  void work(std::size_t t, std::uint64_t g) {
    const TickSchedule& s = *schedule_;
    for (std::size_t k = 0; k < stride_; ++k) {
      const std::size_t u = (t + k) % stride_;
      if (!claim(slots_[u].first, g)) continue;
      for (std::size_t i : s.first[u]) {
        try {
          call(i, s.first_part);
        } catch (...) {
          first_failed_[i].store(g, std::memory_order_relaxed);
        }
        first_done_[i].store(g, std::memory_order_release);
      }
    }
    if (s.first_part == Part::whole) return;
    for (std::size_t k = 0; k < stride_; ++k) {
      const std::size_t u = (t + k) % stride_;
      if (!claim(slots_[u].second, g)) continue;
      for (std::size_t i : s.second[u]) {
        // The first half is running or done (every first list is claimed by now).
        for (std::uint32_t spins = 1; first_done_[i].load(std::memory_order_acquire) != g;
             ++spins) {
          Spinner::pause();
          if ((spins & 63u) == 0) std::this_thread::yield();
        }
        if (first_failed_[i].load(std::memory_order_relaxed) == g) continue;
        try {
          call(i, Part::second);
        } catch (...) {
        }
      }
    }
  }

  static bool claim(std::atomic<std::uint64_t>& slot, std::uint64_t g) {
    return slot.load(std::memory_order_relaxed) != g &&
           slot.exchange(g, std::memory_order_acq_rel) != g;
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

  const std::function<void(std::size_t, Part)>& step_;
  std::size_t stride_ = 1;  ///< threads in all: the workers and the caller
  std::vector<std::thread> threads_;
  std::atomic<std::uint64_t> generation_{0};
  /// Per thread: the last run whose first / second list of that thread was claimed (own cache
  /// line).
  struct alignas(64) Slot {
    std::atomic<std::uint64_t> first{0};
    std::atomic<std::uint64_t> second{0};
  };
  std::vector<Slot> slots_;
  std::atomic<int> remaining_{0};
  std::atomic<bool> stop_{false};
  const TickSchedule* schedule_ = nullptr;
  TickSchedule stride_plan_;
  std::size_t stride_n_ = static_cast<std::size_t>(-1);
  /// Per index: the last run in which its first half (or whole step) finished / threw.
  std::unique_ptr<std::atomic<std::uint64_t>[]> first_done_, first_failed_;
  std::size_t done_size_ = 0;
  std::mutex error_mutex_;
  std::exception_ptr error_;
};

}  // namespace tacit::soccer::detail
