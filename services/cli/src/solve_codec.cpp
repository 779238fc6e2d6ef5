// tacit solve codec: the 128-byte team event codec (version 3), hex in / hex out.
#include <string>
#include <vector>

#include "tacit/cli/event_json.hpp"
#include "tacit/cli/json_input.hpp"
#include "tacit/cli/solve.hpp"
#include "tacit/core/codec.hpp"

namespace tacit::cli {
namespace {

std::string to_hex(const std::vector<std::uint8_t>& bytes) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s;
  s.reserve(bytes.size() * 2);
  for (std::uint8_t b : bytes) {
    s.push_back(kDigits[b >> 4]);
    s.push_back(kDigits[b & 0x0F]);
  }
  return s;
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::vector<std::uint8_t> from_hex(const std::string& s, const std::string& path) {
  if (s.size() % 2 != 0) throw InputError(path + ": odd number of hex digits");
  std::vector<std::uint8_t> out;
  out.reserve(s.size() / 2);
  for (std::size_t i = 0; i < s.size(); i += 2) {
    const int hi = hex_digit(s[i]);
    const int lo = hex_digit(s[i + 1]);
    if (hi < 0 || lo < 0) {
      throw InputError(path + ": not a hex digit at position " +
                       std::to_string(hi < 0 ? i : i + 1));
    }
    out.push_back(static_cast<std::uint8_t>(hi * 16 + lo));
  }
  return out;
}

}  // namespace

nlohmann::ordered_json solve_codec(const nlohmann::json& input) {
  ObjectReader r(input, "input");
  const std::string op = as_string(r.required("op"), r.path_of("op"));
  nlohmann::ordered_json out;
  if (op == "encode") {
    const TeamEvent e = event_from_json(r.required("event"), r.path_of("event"));
    std::size_t max_bytes = kEventMaxBytes;
    if (const nlohmann::json* m = r.optional("max_bytes")) {
      max_bytes = static_cast<std::size_t>(
          as_integer(*m, r.path_of("max_bytes"), kEventMinBytes, kEventMaxBytes));
    }
    r.finish();
    try {
      out["hex"] = to_hex(encode_event(e, max_bytes));
    } catch (const CodecError& err) {
      throw InputError(r.path_of("event") + ": " + err.what());
    }
  } else if (op == "decode") {
    const std::vector<std::uint8_t> bytes =
        from_hex(as_string(r.required("hex"), r.path_of("hex")), r.path_of("hex"));
    DecodeOptions options;
    if (const nlohmann::json* s = r.optional("expected_sender")) {
      options.expected_sender =
          static_cast<RobotId>(as_integer(*s, r.path_of("expected_sender"), 0, 255));
    }
    r.finish();
    const DecodeResult d = decode_event(bytes, options);
    if (!d.ok()) {
      throw InputError(r.path_of("hex") +
                       ": payload rejected: " + std::string(to_string(d.status)));
    }
    out["event"] = event_to_json(d.event);
  } else {
    throw InputError(r.path_of("op") + ": expected \"encode\" or \"decode\", got \"" + op + "\"");
  }
  return out;
}

}  // namespace tacit::cli
