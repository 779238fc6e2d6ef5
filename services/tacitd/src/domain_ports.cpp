#include "tacit/daemon/domain_ports.hpp"

#include <charconv>
#include <fstream>
#include <iterator>
#include <string>

namespace tacit {

PortRange rtps_domain_ports(std::uint32_t domain) {
  const std::uint32_t first = 7400 + 250 * domain;
  return {first, first + 249};
}

namespace {

/// Skips blanks, then reads one decimal number; nullopt if there is none.
std::optional<std::uint32_t> next_number(std::string_view text, std::size_t& pos) {
  while (pos < text.size() && (text[pos] == ' ' || text[pos] == '\t')) ++pos;
  std::uint32_t value = 0;
  const char* begin = text.data() + pos;
  const auto [ptr, ec] = std::from_chars(begin, text.data() + text.size(), value);
  if (ec != std::errc() || ptr == begin) return std::nullopt;
  pos += static_cast<std::size_t>(ptr - begin);
  return value;
}

}  // namespace

std::optional<PortRange> parse_port_range(std::string_view text) {
  std::size_t pos = 0;
  const auto first = next_number(text, pos);
  if (!first || pos >= text.size() || (text[pos] != ' ' && text[pos] != '\t')) return std::nullopt;
  const auto last = next_number(text, pos);
  if (!last) return std::nullopt;
  while (pos < text.size() && (text[pos] == ' ' || text[pos] == '\t' || text[pos] == '\n')) ++pos;
  if (pos != text.size() || *first > *last || *last > 65535) return std::nullopt;
  return PortRange{*first, *last};
}

bool overlaps(PortRange a, PortRange b) {
  return a.first <= b.last && b.first <= a.last;
}

std::optional<PortRange> read_ephemeral_port_range() {
  std::ifstream in("/proc/sys/net/ipv4/ip_local_port_range");
  if (!in) return std::nullopt;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_port_range(text);
}

}  // namespace tacit
