// `tacit solve <cmd>` as a process: exact outputs on hand cases (exit 0, nothing on stderr).
#include <catch2/catch.hpp>

#include <cmath>

#include <nlohmann/json.hpp>

#include "run_tacit.hpp"

using nlohmann::json;
using tacit::test::RunResult;
using tacit::test::solve;

namespace {

// Runs a command that must succeed and returns its stdout.
std::string ok(const std::string& command, const std::string& input) {
  const RunResult r = solve(command, input);
  INFO("stderr: " << r.err);
  REQUIRE(r.exit_code == 0);
  REQUIRE(r.err.empty());
  REQUIRE(!r.out.empty());
  REQUIRE(r.out.back() == '\n');
  return r.out;
}

// Geometry outputs are floating-point results of numerical code: compare to 1e-9 m.
void require_points(const json& got, const std::vector<std::array<double, 2>>& want) {
  REQUIRE(got.is_array());
  REQUIRE(got.size() == want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    INFO("point " << i << " = " << got[i].dump());
    REQUIRE(std::abs(got[i][0].get<double>() - want[i][0]) < 1e-9);
    REQUIRE(std::abs(got[i][1].get<double>() - want[i][1]) < 1e-9);
  }
}

}  // namespace

TEST_CASE("assign: greedy follows column priority / hungarian maximises the total") {
  // Greedy: column 0 -> row 0 (5), column 1 -> row 1 (1): total 6. Optimal: 4 + 4 = 8.
  CHECK(ok("assign", R"({"utility": [[5, 4], [4, 1]], "method": "greedy"})") ==
        "{\"assignment\":[0,1],\"total\":6.0}\n");
  CHECK(ok("assign", R"({"utility": [[5, 4], [4, 1]], "method": "hungarian"})") ==
        "{\"assignment\":[1,0],\"total\":8.0}\n");
  // Without "method" the paper's greedy is used.
  CHECK(ok("assign", R"({"utility": [[5, 4], [4, 1]]})") ==
        "{\"assignment\":[0,1],\"total\":6.0}\n");
  CHECK(ok("assign", R"({"utility": [[1,2,3],[3,2,1],[2,3,1]], "method": "greedy"})") ==
        "{\"assignment\":[2,0,1],\"total\":9.0}\n");
}

TEST_CASE("assign: rectangular and empty matrices") {
  // More agents than tasks: the agent left over gets -1.
  CHECK(ok("assign", R"({"utility": [[1,2],[4,5],[3,3]], "method": "greedy"})") ==
        "{\"assignment\":[-1,0,1],\"total\":7.0}\n");
  // More tasks than agents; two optima (8): the lexicographically smaller [1,2] is chosen.
  CHECK(ok("assign", R"({"utility": [[1,2,3],[4,5,6]], "method": "hungarian"})") ==
        "{\"assignment\":[1,2],\"total\":8.0}\n");
  CHECK(ok("assign", R"({"utility": []})") == "{\"assignment\":[],\"total\":0.0}\n");
  CHECK(ok("assign", R"({"utility": [[], []]})") == "{\"assignment\":[-1,-1],\"total\":0.0}\n");
  CHECK(ok("assign", R"({"utility": [[0.5, 0.25]]})") == "{\"assignment\":[0],\"total\":0.5}\n");
}

TEST_CASE("dbscan: labels from 0 in order of first appearance / -1 noise / a point counts itself") {
  CHECK(
      ok("dbscan",
         R"({"points": [[0,0],[0.1,0],[5,5],[0.2,0],[9,9],[5.1,5]], "eps": 0.15, "min_pts": 2})") ==
      "{\"labels\":[0,0,1,0,-1,1]}\n");
  // min_pts = 1: every point is a core point, isolated ones are their own cluster.
  CHECK(ok("dbscan", R"({"points": [[0,0],[3,0]], "eps": 1, "min_pts": 1})") ==
        "{\"labels\":[0,1]}\n");
  // Border point 0 (2 neighbours incl. itself) joins the cluster of core point 1.
  CHECK(ok("dbscan", R"({"points": [[0,0],[0.5,0],[1,0],[1.5,0],[10,0]], "eps": 0.5,
                         "min_pts": 3})") == "{\"labels\":[0,0,0,0,-1]}\n");
  CHECK(ok("dbscan", R"({"points": [], "eps": 1, "min_pts": 1})") == "{\"labels\":[]}\n");
}

TEST_CASE("voronoi: nodes / node-node edges and boundary crossings of hand cases") {
  // Two triangles sharing the edge (0,0)-(2,0): circumcentres (1, +-0.75) joined by x = 1;
  // the four outer bisectors (directions (+-2, +-1)) leave the bounds at x = -2 and x = 4.
  json v = json::parse(ok("voronoi", R"({"sites": [[0,0],[2,0],[1,2],[1,-2]],
                                         "bounds": [-2,-3,4,3]})"));
  require_points(v["nodes"], {{1.0, -0.75}, {1.0, 0.75}});
  CHECK(v["edges"] == json::parse("[[0,1]]"));
  require_points(v["boundary_nodes"], {{-2, -2.25}, {-2, 2.25}, {4, -2.25}, {4, 2.25}});

  // One triangle: circumcentre (0, 0.75); three rays.
  v = json::parse(ok("voronoi", R"({"sites": [[-1,0],[1,0],[0,2]], "bounds": [-3,-3,3,3]})"));
  require_points(v["nodes"], {{0.0, 0.75}});
  CHECK(v["edges"] == json::array());
  require_points(v["boundary_nodes"], {{-3, 2.25}, {0, -3}, {3, 2.25}});

  // Four cocircular sites: one node of degree 4.
  v = json::parse(
      ok("voronoi", R"({"sites": [[1,1],[-1,1],[-1,-1],[1,-1]], "bounds": [-3,-3,3,3]})"));
  require_points(v["nodes"], {{0, 0}});
  require_points(v["boundary_nodes"], {{-3, 0}, {0, -3}, {0, 3}, {3, 0}});

  CHECK(ok("voronoi", R"({"sites": [], "bounds": [-3,-3,3,3]})") ==
        "{\"nodes\":[],\"edges\":[],\"boundary_nodes\":[]}\n");
}

TEST_CASE("elvd: point sites equal the point Voronoi - an area of interest moves the node") {
  json v = json::parse(ok("elvd", R"({"sites": [{"at":[0,0],"dir":[0,0],"f":0},
      {"at":[2,0],"dir":[0,0],"f":0}, {"at":[1,2],"dir":[1,0],"f":0},
      {"at":[1,-2],"dir":[0,0],"f":0}], "bounds": [-2,-3,4,3]})"));
  require_points(v["nodes"], {{1.0, -0.75}, {1.0, 0.75}});
  require_points(v["boundary_nodes"], {{-2, -2.25}, {-2, 2.25}, {4, -2.25}, {4, 2.25}});
  CHECK(v["complete"] == true);
  CHECK(v.size() == 3);

  // Site (0,2) with an area of interest of 1 m pointing down: foci (0,2), (0,1). On x = 0 the
  // distances 2*sqrt(1 + y^2) and (2 - y) + (1 - y) - 1 agree at y = 0 (not 0.75 as for points).
  v = json::parse(ok("elvd", R"({"sites": [{"at":[-1,0],"dir":[0,0],"f":0},
      {"at":[1,0],"dir":[0,0],"f":0}, {"at":[0,2],"dir":[0,-1],"f":1}],
      "bounds": [-3,-3,3,3]})"));
  require_points(v["nodes"], {{0.0, 0.0}});
  REQUIRE(v["boundary_nodes"].size() == 3);
  // The bottom crossing is the bisector x = 0 of the two point sites.
  CHECK(std::abs(v["boundary_nodes"][1][0].get<double>()) < 1e-9);
  CHECK(v["boundary_nodes"][1][1] == -3.0);
}

TEST_CASE("codec: encode gives the documented bytes as hex / decode gives the event back") {
  const std::string event = R"({"sender": 3, "stamp": 123.45, "reasons": ["periodic", "ball_found"],
    "game_state": "playing", "pose": {"position": [1.25, -0.5], "heading": 1.5707963267948966},
    "pose_confidence": 0.6, "velocity": [0.25, -0.15], "walk_target": [2, 1], "role": 2,
    "fallen": false, "penalized": false, "loss": 0.25, "ball_valid": true,
    "ball_position": [3.5, 0.75],
    "ball_velocity": [-1, 0.5], "ball_confidence": 0.2, "ball_age": 0.5,
    "obstacles": [{"position": [-1, 0.25], "heading": 1.5707963267948966, "confidence": 1}],
    "counter": 4, "acks": [2, 15, 4],
    "relays": [{"origin": 1, "counter": 2, "stamp": 122.5,
                "pose": {"position": [-4, 0.5], "heading": 0}, "walk_target": [-4.5, 0],
                "role": 0, "fallen": false, "penalized": true, "restart": true, "loss": 0.5,
                "ball_valid": true, "ball_position": [3.5, 0.5], "ball_velocity": [0, 0],
                "ball_confidence": 1}]})";
  // 352 stream bits, 52 bytes. The sender's loss 0.25 is q = 4 (3.75 rounded) in stream bits
  // 70..73; the relay's restart flag is stream bit 300 (origin at 213, then 25 bits of relay
  // head and 62 of its record), its loss 0.5 is q = 8 (7.5, half away from zero) in 301..304.
  const std::string hex =
      "0303393000000300a33e707e2064200301f58a25605768cc82fe82214fc1f91900f427c817009ccb00808f03"
      "00187b850c0000fc";
  CHECK(ok("codec", R"({"op": "encode", "event": )" + event + "}") ==
        "{\"hex\":\"" + hex + "\"}\n");
  // Confidences come back at 1/63: 0.6 as 38/63, 0.2 as 13/63; losses at 1/15: 4/15, 8/15.
  CHECK(ok("codec", R"({"op": "decode", "hex": ")" + hex + "\"}") ==
        "{\"event\":{\"sender\":3,\"stamp\":123.45,\"reasons\":[\"periodic\",\"ball_found\"],"
        "\"game_state\":\"playing\",\"pose\":{\"position\":[1.25,-0.5],"
        "\"heading\":1.5707963267948966},\"pose_confidence\":0.6031746031746031,"
        "\"velocity\":[0.25,-0.15],\"walk_target\":[2.0,1.0],\"role\":2,\"fallen\":false,"
        "\"penalized\":false,\"restart\":false,\"loss\":0.26666666666666666,\"ball_valid\":true,"
        "\"ball_position\":[3.5,0.75],\"ball_velocity\":[-1.0,0.5],"
        "\"ball_confidence\":0.20634920634920634,\"ball_age\":0.5,"
        "\"obstacles\":[{\"position\":[-1.0,0.25],\"heading\":1.5707963267948966,"
        "\"confidence\":1.0}],\"counter\":4,\"acks\":[2,15,4],\"relays\":[{\"origin\":1,"
        "\"counter\":2,\"stamp\":122.5,\"pose\":{\"position\":[-4.0,0.5],\"heading\":0.0},"
        "\"walk_target\":[-4.5,0.0],\"role\":0,\"fallen\":false,\"penalized\":true,"
        "\"restart\":true,\"loss\":0.5333333333333333,\"ball_valid\":true,"
        "\"ball_position\":[3.5,0.5],"
        "\"ball_velocity\":[0.0,0.0],\"ball_confidence\":1.0}]}}\n");
  // Upper-case hex digits are accepted; the expected-sender hook passes for the right sender.
  std::string upper = hex;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  CHECK(json::parse(ok("codec", R"({"op": "decode", "expected_sender": 3, "hex": ")" + upper +
                                    "\"}"))["event"]["sender"] == 3);
}

TEST_CASE("codec: omitted event fields take TeamEvent defaults - values are quantised") {
  // The smallest payload: 22 bytes (role 15 = none in stream bits 63..66, 109 stream bits).
  CHECK(ok("codec", R"({"op": "encode", "event": {"sender": 3, "stamp": 123.45}})") ==
        "{\"hex\":\"03033930000000000300000000000080070000000000\"}\n");
  // restart: stream bit 69 (record offset 62, after penalized and before ball_valid).
  CHECK(ok("codec",
           R"({"op": "encode", "event": {"sender": 3, "stamp": 123.45, "restart": true}})") ==
        "{\"hex\":\"03033930000000000300000000000080270000000000\"}\n");
  // loss: stream bits 70..73 (record offset 63, after restart and before ball_valid); 0.5 is
  // q = 8 (7.5, half away from zero), bit 73.
  CHECK(ok("codec", R"({"op": "encode", "event": {"sender": 3, "stamp": 123.45, "loss": 0.5}})") ==
        "{\"hex\":\"03033930000000000300000000000080070200000000\"}\n");
  const json hex = json::parse(ok(
      "codec", R"({"op": "encode", "event": {"sender": 1, "pose": {"position": [1.2344, 100]}}})"));
  const json back =
      json::parse(ok("codec", R"({"op": "decode", "hex": )" + hex["hex"].dump() + "}"));
  CHECK(back["event"]["pose"]["position"] == json::parse("[1.23, 20.47]"));
  CHECK(back["event"]["loss"] == 0.0);
  // loss saturates to [0, 1] like the confidences.
  const json high = json::parse(
      ok("codec", R"({"op": "encode", "event": {"sender": 1, "loss": 7, "relays": [{"origin": 2,
                  "loss": -3}]}})"));
  const json high_back =
      json::parse(ok("codec", R"({"op": "decode", "hex": )" + high["hex"].dump() + "}"));
  CHECK(high_back["event"]["loss"] == 1.0);
  CHECK(high_back["event"]["relays"][0]["loss"] == 0.0);
}

TEST_CASE("codec: max_bytes keeps the most confident obstacles that fit") {
  // Sender 1, no ball, no acks: 109 stream bits. max_bytes 33 holds 200: two obstacles of 38
  // bits (185 bits, a 32-byte payload), the two most confident.
  const std::string obstacles =
      R"([{"position":[1,0],"confidence":0.2},{"position":[2,0],"confidence":0.9},
          {"position":[3,0],"confidence":0.5},{"position":[4,0],"confidence":0.1},
          {"position":[5,0],"confidence":0.7}])";
  const json enc = json::parse(
      ok("codec", R"({"op": "encode", "max_bytes": 33, "event": {"sender": 1, "obstacles": )" +
                      obstacles + "}}"));
  CHECK(enc["hex"].get<std::string>().size() == 2 * 32);
  const json dec =
      json::parse(ok("codec", R"({"op": "decode", "hex": )" + enc["hex"].dump() + "}"));
  const json& obs = dec["event"]["obstacles"];
  REQUIRE(obs.size() == 2);
  CHECK(obs[0]["position"] == json::parse("[2.0, 0.0]"));
  CHECK(obs[1]["position"] == json::parse("[5.0, 0.0]"));
}

TEST_CASE("solve reads its input from the file given with --in") {
  tacit::test::TempDir dir;
  const auto file = dir.path / "assign.json";
  std::ofstream(file) << R"({"utility": [[5, 4], [4, 1]], "method": "hungarian"})";
  const RunResult r = tacit::test::run_tacit({"solve", "assign", "--in", file.string()}, "");
  CHECK(r.exit_code == 0);
  CHECK(r.err.empty());
  CHECK(r.out == "{\"assignment\":[1,0],\"total\":8.0}\n");
}
