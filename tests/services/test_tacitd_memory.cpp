// The daemon's memory reader (services/tacitd memory_usage): the /proc/self/status parser on
// fixed text, and the live reading of this test process.
#include <catch2/catch.hpp>

#include <cstdint>
#include <memory>
#include <vector>

#include "tacit/daemon/memory_usage.hpp"

namespace tacit {
namespace {

constexpr const char* kStatus =
    "Name:\ttacitd\n"
    "VmPeak:\t  812345 kB\n"
    "VmHWM:\t   18660 kB\n"
    "VmRSS:\t   18350 kB\n"
    "VmRSSX:\t   1 kB\n"
    "Threads:\t9\n"
    "VmBad:\t  lots kB\n";

TEST_CASE("proc_status_kb reads the value of exactly the named key") {
  CHECK(proc_status_kb(kStatus, "VmRSS") == 18350);
  CHECK(proc_status_kb(kStatus, "VmHWM") == 18660);
  CHECK(proc_status_kb(kStatus, "VmPeak") == 812345);
  CHECK(proc_status_kb(kStatus, "Threads") == 9);
  CHECK_FALSE(proc_status_kb(kStatus, "VmSwap").has_value());  // missing
  CHECK_FALSE(proc_status_kb(kStatus, "VmBad").has_value());   // not a number
  CHECK_FALSE(proc_status_kb(kStatus, "Vm").has_value());      // a prefix is not a key
  CHECK_FALSE(proc_status_kb("", "VmRSS").has_value());
  CHECK(proc_status_kb("VmRSS:42", "VmRSS") == 42);  // last line without a newline
}

TEST_CASE("read_memory_usage sees this process and its heap grow") {
  const MemoryUsage before = read_memory_usage();
  CHECK(before.rss_kb > 0);
  CHECK(before.peak_rss_kb >= before.rss_kb);
  CHECK(before.heap_in_use_bytes >= 0);
  CHECK(before.heap_free_bytes >= 0);
  // 64 blocks of 64 kB touched: the resident set grows by most of 4 MB. (The heap counters come
  // from glibc's allocator and read 0 under a sanitizer's allocator, so they are not compared.)
  std::vector<std::unique_ptr<std::uint8_t[]>> blocks;
  for (int i = 0; i < 64; ++i) {
    blocks.push_back(std::make_unique<std::uint8_t[]>(64 * 1024));
    for (int k = 0; k < 64 * 1024; k += 512) blocks.back()[k] = static_cast<std::uint8_t>(k);
  }
  const MemoryUsage after = read_memory_usage();
  CHECK(after.peak_rss_kb >= after.rss_kb);
  CHECK(after.rss_kb >= before.rss_kb + 2048);
}

}  // namespace
}  // namespace tacit
