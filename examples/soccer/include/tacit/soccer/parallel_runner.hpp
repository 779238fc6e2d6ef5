#pragma once
// Running many self-contained jobs (matches, duels) on `jobs` threads: each job is one call of
// `run_one(config)` on whichever thread takes it next, and the results come back in the order
// of the configs, so they do not depend on the number of threads. Header-only (a template over
// the config and result types); run_matches and run_duels are its two uses.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace tacit::soccer {

/// Runs run_one(configs[i]) for every i on min(jobs, configs) threads; `progress(done, total,
/// result)` after each, from the worker thread, serialised by a mutex. jobs < 1 throws
/// std::invalid_argument (`who` names the caller). If a job throws, the remaining queued jobs
/// are skipped, the threads are joined, and the first exception (in config order) is rethrown.
template <class Result, class Config, class RunOne, class Progress>
std::vector<Result> run_in_parallel(std::span<const Config> configs, int jobs, const char* who,
                                    const RunOne& run_one, const Progress& progress) {
  if (jobs < 1) throw std::invalid_argument(std::string(who) + ": jobs must be >= 1");
  std::vector<Result> results(configs.size());
  std::vector<std::exception_ptr> errors(configs.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex progress_mutex;
  std::size_t done = 0;
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= configs.size() || failed.load()) return;
      try {
        results[i] = run_one(configs[i]);
      } catch (...) {
        errors[i] = std::current_exception();
        failed.store(true);
        continue;
      }
      std::lock_guard<std::mutex> lock(progress_mutex);
      ++done;
      if (progress) progress(done, configs.size(), results[i]);
    }
  };
  const std::size_t threads = std::min<std::size_t>(static_cast<std::size_t>(jobs),
                                                    std::max<std::size_t>(1, configs.size()));
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(threads);
    for (std::size_t t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return results;
}

}  // namespace tacit::soccer
