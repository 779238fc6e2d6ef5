#pragma once
// The daemon's own memory, for its statistics file and the memory soak (docs/reliability.md):
// resident set and its peak from /proc/self/status, and the C heap as glibc's allocator sees it
// (mallinfo2). RSS alone cannot tell a leak from allocator caching; heap bytes in use can.
#include <cstdint>
#include <optional>
#include <string_view>

namespace tacit {

struct MemoryUsage {
  std::int64_t rss_kb = -1;            ///< VmRSS; −1 when /proc/self/status could not be read
  std::int64_t peak_rss_kb = -1;       ///< VmHWM (high-water mark of the resident set)
  std::int64_t heap_in_use_bytes = 0;  ///< mallinfo2: uordblks + hblkhd (allocated, all arenas)
  std::int64_t heap_free_bytes = 0;    ///< mallinfo2: fordblks (free, kept by the allocator)
};

/// Reads the current process's memory usage. Never throws; fields it cannot read stay −1 / 0.
MemoryUsage read_memory_usage();

/// The value in kB of the line `key:` of a /proc/<pid>/status text ("VmRSS:   18000 kB"), or
/// nullopt when the key is missing or its value is not a number.
std::optional<std::int64_t> proc_status_kb(std::string_view status_text, std::string_view key);

}  // namespace tacit
