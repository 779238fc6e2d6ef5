// Invalid input to `tacit`: exit code 2, nothing on stdout, exactly one line on stderr that says
// what is wrong.
#include <catch2/catch.hpp>

#include <algorithm>

#include "run_tacit.hpp"

using tacit::test::RunResult;

namespace {

void require_input_error(const RunResult& r, const std::string& needle) {
  INFO("stdout: " << r.out);
  INFO("stderr: " << r.err);
  REQUIRE(r.exit_code == 2);
  REQUIRE(r.out.empty());
  REQUIRE(!r.err.empty());
  REQUIRE(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  REQUIRE(r.err.back() == '\n');
  REQUIRE(r.err.find(needle) != std::string::npos);
}

void bad(const std::string& command, const std::string& input, const std::string& needle) {
  INFO("input: " << input);
  require_input_error(tacit::test::solve(command, input), needle);
}

}  // namespace

TEST_CASE("malformed JSON / empty input / trailing garbage") {
  bad("assign", "{", "invalid JSON");
  bad("assign", "", "invalid JSON");
  bad("assign", R"({"utility": [[1]]} {})", "invalid JSON");
  bad("dbscan", R"({"points": [[0,0]], "eps": 1, "min_pts": 1,})", "invalid JSON");
}

TEST_CASE("NaN and overflowing numbers are refused") {
  bad("assign", R"({"utility": [[1, NaN]]})", "invalid JSON");
  bad("dbscan", R"({"points": [[0, 0]], "eps": 1e999, "min_pts": 1})", "invalid JSON");
  bad("codec", R"({"op": "encode", "event": {"stamp": -1e400}})", "invalid JSON");
  bad("codec", R"({"op": "encode", "event": {"sender": 1, "loss": NaN}})", "invalid JSON");
}

TEST_CASE("unknown command and bad arguments") {
  require_input_error(tacit::test::solve("frobnicate", "{}"), "unknown command 'frobnicate'");
  require_input_error(tacit::test::run_tacit({}, ""), "no command given");
  require_input_error(tacit::test::run_tacit({"solve"}, ""), "cmd is required");
  require_input_error(tacit::test::run_tacit({"bogus"}, ""), "bogus");
  require_input_error(tacit::test::run_tacit({"solve", "assign", "extra"}, "{}"), "extra");
  require_input_error(
      tacit::test::run_tacit({"solve", "assign", "--in", "/nonexistent/x.json"}, ""),
      "cannot open input file");
}

TEST_CASE("missing keys") {
  bad("assign", R"({"method": "greedy"})", "missing key 'utility'");
  bad("dbscan", R"({"points": [], "eps": 1})", "missing key 'min_pts'");
  bad("dbscan", R"({"eps": 1, "min_pts": 1})", "missing key 'points'");
  bad("voronoi", R"({"sites": []})", "missing key 'bounds'");
  bad("elvd", R"({"sites": [{"at": [0, 0], "f": 0}], "bounds": [0, 0, 1, 1]})",
      "input.sites[0]: missing key 'dir'");
  bad("codec", R"({"event": {}})", "missing key 'op'");
  bad("codec", R"({"op": "encode"})", "missing key 'event'");
  bad("codec", R"({"op": "decode"})", "missing key 'hex'");
}

TEST_CASE("unknown keys are refused / not ignored") {
  bad("assign", R"({"utility": [[1]], "methd": "greedy"})", "unknown key 'methd'");
  bad("codec", R"({"op": "encode", "event": {"sendr": 1}})", "input.event: unknown key 'sendr'");
  bad("codec", R"({"op": "encode", "event": {"pose": {"x": 1}}})",
      "input.event.pose: unknown key 'x'");
}

TEST_CASE("wrong types") {
  bad("assign", "[1, 2]", "input: expected an object, got array");
  bad("assign", R"({"utility": "matrix"})", "input.utility: expected an array, got string");
  bad("assign", R"({"utility": [[1, "2"]]})", "input.utility[0][1]: expected a number, got string");
  bad("assign", R"({"utility": [[1], 2]})", "input.utility[1]: expected an array");
  bad("assign", R"({"utility": [[1]], "method": 3})", "input.method: expected a string");
  bad("dbscan", R"({"points": [[0, 0]], "eps": "1", "min_pts": 1})",
      "input.eps: expected a number");
  bad("dbscan", R"({"points": [[0, 0]], "eps": 1, "min_pts": 1.5})",
      "input.min_pts: expected an integer");
  bad("dbscan", R"({"points": [[0, 0, 0]], "eps": 1, "min_pts": 1})",
      "input.points[0]: expected [x, y]");
  bad("voronoi", R"({"sites": {}, "bounds": [0, 0, 1, 1]})", "input.sites: expected an array");
  bad("voronoi", R"({"sites": [], "bounds": [0, 0, 1]})",
      "input.bounds: expected [xmin, ymin, xmax, ymax]");
  bad("elvd", R"({"sites": [[0, 0]], "bounds": [0, 0, 1, 1]})",
      "input.sites[0]: expected an object");
  bad("codec", R"({"op": 1})", "input.op: expected a string");
  bad("codec", R"({"op": "encode", "event": {"fallen": "yes"}})",
      "input.event.fallen: expected true or false");
  bad("codec", R"({"op": "encode", "event": {"reasons": 3}})",
      "input.event.reasons: expected an array");
  bad("codec", R"({"op": "encode", "event": {"loss": "6 %"}})",
      "input.event.loss: expected a number, got string");
  bad("codec",
      R"({"op": "encode", "event": {"sender": 1, "relays": [{"origin": 2, "loss": [0]}]}})",
      "input.event.relays[0].loss: expected a number, got array");
  bad("codec", R"({"op": "decode", "hex": 1234})", "input.hex: expected a string");
}

TEST_CASE("values out of range") {
  bad("assign", R"({"utility": [[1, -1]]})", "negative");
  bad("assign", R"({"utility": [[1, 2], [3]]})", "input.utility[1]: has 1 entries, row 0 has 2");
  bad("assign", R"({"utility": [[1]], "method": "auction"})",
      "expected \"greedy\" or \"hungarian\"");
  bad("dbscan", R"({"points": [], "eps": -1, "min_pts": 1})", "input.eps: must be >= 0");
  bad("dbscan", R"({"points": [], "eps": 1, "min_pts": 0})", "input.min_pts: 0 is not in [1,");
  bad("voronoi", R"({"sites": [], "bounds": [1, 0, 0, 1]})", "xmin < xmax");
  bad("voronoi", R"({"sites": [[5000, 0], [0, 1], [1, 0]], "bounds": [0, 0, 1, 1]})",
      "site 0 exceeds the coordinate limit");
  bad("elvd", R"({"sites": [{"at": [0, 0], "dir": [1, 0], "f": -1}], "bounds": [0, 0, 1, 1]})",
      "input.sites[0].f: must be >= 0");
  bad("codec", R"({"op": "transcode"})", "expected \"encode\" or \"decode\"");
  bad("codec", R"({"op": "encode", "event": {"sender": 300}})", "sender");
  bad("codec", R"({"op": "encode", "event": {"sender": 1e10}})", "input.event.sender");
  bad("codec", R"({"op": "encode", "event": {"reasons": ["boredom"]}})",
      "unknown reason 'boredom'");
  bad("codec", R"({"op": "encode", "event": {"game_state": "halftime"}})", "unknown game state");
  bad("codec", R"({"op": "encode", "max_bytes": 200, "event": {}})",
      "input.max_bytes: 200 is not in [22, 128]");
  bad("codec", R"({"op": "encode", "event": {"sender": 0}})", "sender 0 not in [1, 31]");
  bad("codec", R"({"op": "encode", "event": {"sender": 1, "counter": 15}})",
      "counter 15 not in [0, 14]");
  bad("codec", R"({"op": "encode", "event": {"sender": 1, "counter": 256}})",
      "input.event.counter: 256 is not in [0, 255]");
  bad("codec", R"({"op": "encode", "event": {"sender": 1, "acks": [1, 16]}})",
      "acks[1] 16 not in [0, 15]");
  bad("codec", R"({"op": "encode", "event": {"sender": 1, "relays": [{"origin": 1}]}})",
      "relays[0].counter 0 is the event's own counter");
  bad("codec", R"({"op": "encode", "event": {"sender": 1, "relays": [{"origin": 2, "x": 1}]}})",
      "input.event.relays[0]: unknown key 'x'");
  bad("codec", R"({"op": "encode", "max_bytes": 28, "event": {"sender": 1, "ball_valid": true}})",
      "need 29 bytes, more than max_bytes 28");
}

TEST_CASE("codec decode: bad hex and every reject reason reach the user") {
  // The smallest payload (sender 3), and one with a relay (sender 3, relay origin 1 in stream
  // bits 213..217, from bit 5 of byte 34 = hex digits 68..69; 0x27 -> 0x07 makes it 0).
  const std::string good = "03033930000000000300000000000080070000000000";
  const std::string relay =
      "0303393000000300a33e707e2064200301f58a25605768cc82fe82214fc1f91900f427c817009ccb00808f03"
      "00187b850c0000fc";
  bad("codec", R"({"op": "decode", "hex": "abc"})", "odd number of hex digits");
  bad("codec", R"({"op": "decode", "hex": "zz"})", "not a hex digit at position 0");
  bad("codec", R"({"op": "decode", "hex": ""})", "payload rejected: truncated");
  bad("codec", R"({"op": "decode", "hex": ")" + good.substr(0, 40) + "\"}",
      "payload rejected: truncated");
  bad("codec", R"({"op": "decode", "hex": "01)" + good.substr(2) + "\"}",
      "payload rejected: bad_version");
  bad("codec", R"({"op": "decode", "hex": ")" + good + "00\"}", "payload rejected: trailing_bytes");
  bad("codec", R"({"op": "decode", "hex": "03)" + std::string(256, '0') + "\"}",
      "payload rejected: bad_length");
  bad("codec", R"({"op": "decode", "hex": ")" + good.substr(0, 2) + "00" + good.substr(4) + "\"}",
      "payload rejected: out_of_range");
  bad("codec",
      R"({"op": "decode", "hex": ")" + relay.substr(0, 68) + "07" + relay.substr(70) + "\"}",
      "payload rejected: bad_relay");
  bad("codec", R"({"op": "decode", "expected_sender": 4, "hex": ")" + good + "\"}",
      "payload rejected: unexpected_sender");
}
