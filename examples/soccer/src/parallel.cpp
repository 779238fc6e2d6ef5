#include "tacit/soccer/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace tacit::soccer {

std::vector<MatchResult> run_matches(std::span<const MatchConfig> configs,
                                     const AgentFactory& factory, int jobs,
                                     const ProgressFn& progress) {
  if (jobs < 1) throw std::invalid_argument("run_matches: jobs must be >= 1");
  std::vector<MatchResult> results(configs.size());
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
        results[i] = run_match(configs[i], factory);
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
