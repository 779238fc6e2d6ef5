#include "tacit/daemon/memory_usage.hpp"

#include <malloc.h>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <iterator>
#include <string>

namespace tacit {

std::optional<std::int64_t> proc_status_kb(std::string_view status_text, std::string_view key) {
  std::size_t pos = 0;
  while (pos < status_text.size()) {
    const std::size_t end = std::min(status_text.find('\n', pos), status_text.size());
    const std::string_view line = status_text.substr(pos, end - pos);
    pos = end + 1;
    if (line.size() <= key.size() || line.substr(0, key.size()) != key || line[key.size()] != ':')
      continue;
    std::size_t first = key.size() + 1;
    while (first < line.size() && (line[first] == ' ' || line[first] == '\t')) ++first;
    std::int64_t value = 0;
    const auto [ptr, ec] = std::from_chars(line.data() + first, line.data() + line.size(), value);
    if (ec != std::errc() || ptr == line.data() + first) return std::nullopt;
    return value;
  }
  return std::nullopt;
}

MemoryUsage read_memory_usage() {
  MemoryUsage usage;
  std::ifstream in("/proc/self/status");
  if (in) {
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    usage.rss_kb = proc_status_kb(text, "VmRSS").value_or(-1);
    usage.peak_rss_kb = proc_status_kb(text, "VmHWM").value_or(-1);
  }
  const struct mallinfo2 info = mallinfo2();
  usage.heap_in_use_bytes = static_cast<std::int64_t>(info.uordblks + info.hblkhd);
  usage.heap_free_bytes = static_cast<std::int64_t>(info.fordblks);
  return usage;
}

}  // namespace tacit
