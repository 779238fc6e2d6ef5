#include "tacit/soccer/sim_params_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <variant>
#include <vector>

namespace tacit::soccer {
namespace {

using Target = std::variant<double*, int*, bool*>;

struct Field {
  std::string key;
  Target target;
};

struct Group {
  std::string name;  ///< empty: top level
  std::vector<Field> fields;
};

/// Every SimParams field, grouped as in the struct (the one list the reader and the writer use),
/// in four parts.
void add_world_groups(SimParams& p, std::vector<Group>& out) {
  FieldDimensions& f = p.field;
  BallParams& b = p.ball;
  WalkParams& w = p.walk;
  KickParams& k = p.kick;
  out.push_back({"",
                 {{"own_players", &p.own_players},
                  {"opponent_players", &p.opponent_players},
                  {"tick_hz", &p.tick_hz},
                  {"substeps", &p.substeps},
                  {"cognition_hz", &p.cognition_hz}}});
  out.push_back({"field",
                 {{"length", &f.length},
                  {"width", &f.width},
                  {"border", &f.border},
                  {"goal_width", &f.goal_width},
                  {"goal_area_length", &f.goal_area_length},
                  {"goal_area_width", &f.goal_area_width},
                  {"penalty_area_length", &f.penalty_area_length},
                  {"penalty_area_width", &f.penalty_area_width},
                  {"penalty_mark_distance", &f.penalty_mark_distance},
                  {"centre_circle_radius", &f.centre_circle_radius}}});
  out.push_back({"ball",
                 {{"radius", &b.radius},
                  {"deceleration", &b.deceleration},
                  {"robot_restitution", &b.robot_restitution},
                  {"max_speed", &b.max_speed}}});
  out.push_back({"walk",
                 {{"forward_max", &w.forward_max},
                  {"backward_max", &w.backward_max},
                  {"sideways_max", &w.sideways_max},
                  {"turn_max", &w.turn_max},
                  {"robot_radius", &w.robot_radius}}});
  out.push_back({"kick",
                 {{"reach", &k.reach},
                  {"cone_half_angle", &k.cone_half_angle},
                  {"duration_min", &k.duration_min},
                  {"duration_max", &k.duration_max},
                  {"speed_mean", &k.speed_mean},
                  {"speed_stddev", &k.speed_stddev},
                  {"direction_stddev", &k.direction_stddev},
                  {"max_direction_offset", &k.max_direction_offset}}});
}

void add_rules_groups(SimParams& p, std::vector<Group>& out) {
  FallParams& fa = p.fall;
  PenaltyParams& pe = p.penalty;
  GameParams& g = p.game;
  out.push_back({"fall",
                 {{"rate_per_min", &fa.rate_per_min},
                  {"contact_rate_per_s", &fa.contact_rate_per_s},
                  {"down_min", &fa.down_min},
                  {"down_max", &fa.down_max},
                  {"getup_position_stddev", &fa.getup_position_stddev},
                  {"getup_heading_stddev", &fa.getup_heading_stddev}}});
  out.push_back({"penalty",
                 {{"enabled", &pe.enabled},
                  {"duration", &pe.duration},
                  {"pushing_rate_per_s", &pe.pushing_rate_per_s},
                  {"pushing_min_speed", &pe.pushing_min_speed},
                  {"leave_field_margin", &pe.leave_field_margin}}});
  out.push_back({"game",
                 {{"half_minutes", &g.half_minutes},
                  {"halves", &g.halves},
                  {"ready_max_s", &g.ready_max_s},
                  {"placement_tolerance", &g.placement_tolerance},
                  {"set_s", &g.set_s},
                  {"own_kickoff_first", &g.own_kickoff_first},
                  {"swap_sides", &g.swap_sides}}});
}

void add_perception_groups(SimParams& p, std::vector<Group>& out) {
  PerceptionParams& q = p.perception;
  out.push_back({"perception",
                 {{"camera_half_fov", &q.camera_half_fov},
                  {"head_scan_amplitude", &q.head_scan_amplitude},
                  {"head_scan_period", &q.head_scan_period},
                  {"head_max_speed", &q.head_max_speed},
                  {"head_track_ball_distance", &q.head_track_ball_distance},
                  {"min_range", &q.min_range},
                  {"ball_range", &q.ball_range},
                  {"obstacle_range", &q.obstacle_range},
                  {"landmark_range", &q.landmark_range},
                  {"goal_post_range", &q.goal_post_range},
                  {"ball_detect_near", &q.ball_detect_near},
                  {"ball_detect_far", &q.ball_detect_far},
                  {"obstacle_detect_near", &q.obstacle_detect_near},
                  {"obstacle_detect_far", &q.obstacle_detect_far},
                  {"landmark_detect", &q.landmark_detect},
                  {"ball_range_noise_base", &q.ball_range_noise_base},
                  {"ball_range_noise_per_metre", &q.ball_range_noise_per_metre},
                  {"ball_bearing_noise", &q.ball_bearing_noise},
                  {"obstacle_range_noise_base", &q.obstacle_range_noise_base},
                  {"obstacle_range_noise_per_metre", &q.obstacle_range_noise_per_metre},
                  {"obstacle_bearing_noise", &q.obstacle_bearing_noise},
                  {"landmark_range_noise_base", &q.landmark_range_noise_base},
                  {"landmark_range_noise_per_metre", &q.landmark_range_noise_per_metre},
                  {"landmark_bearing_noise", &q.landmark_bearing_noise},
                  {"ball_false_positive_rate", &q.ball_false_positive_rate},
                  {"obstacle_false_positive_rate", &q.obstacle_false_positive_rate},
                  {"kind_range", &q.kind_range},
                  {"kind_correct_probability", &q.kind_correct_probability},
                  {"facing_range", &q.facing_range},
                  {"facing_probability", &q.facing_probability},
                  {"facing_noise", &q.facing_noise},
                  {"odometry_translation_noise", &q.odometry_translation_noise},
                  {"odometry_rotation_noise", &q.odometry_rotation_noise},
                  {"odometry_floor", &q.odometry_floor},
                  {"placement_hint_confidence", &q.placement_hint_confidence}}});
}

void add_play_groups(SimParams& p, std::vector<Group>& out) {
  OpponentParams& o = p.opponents;
  BehaviourParams& be = p.behaviour;
  SkillParams& s = p.skills;
  out.push_back({"opponents",
                 {{"chasers", &o.chasers},
                  {"chaser_hysteresis", &o.chaser_hysteresis},
                  {"second_chaser_gap", &o.second_chaser_gap},
                  {"marking_gap", &o.marking_gap},
                  {"defender_depth1", &o.defender_depth1},
                  {"defender_depth2", &o.defender_depth2},
                  {"keeper_depth", &o.keeper_depth},
                  {"shoot_range", &o.shoot_range}}});
  out.push_back({"behaviour",
                 {{"slow_radius", &be.slow_radius},
                  {"omni_radius", &be.omni_radius},
                  {"turn_gain", &be.turn_gain},
                  {"turn_in_place_angle", &be.turn_in_place_angle},
                  {"arrive_tolerance", &be.arrive_tolerance},
                  {"heading_tolerance", &be.heading_tolerance},
                  {"ball_clearance", &be.ball_clearance},
                  {"kick_spot_gap", &be.kick_spot_gap},
                  {"kick_distance_tolerance", &be.kick_distance_tolerance},
                  {"kick_angle_tolerance", &be.kick_angle_tolerance},
                  {"approach_detour", &be.approach_detour}}});
  out.push_back({"skills",
                 {{"shot_range", &s.shot_range},
                  {"shot_speed", &s.shot_speed},
                  {"line_clearance", &s.line_clearance},
                  {"aim_inset", &s.aim_inset},
                  {"pass_min", &s.pass_min},
                  {"pass_max", &s.pass_max},
                  {"pass_arrival_speed", &s.pass_arrival_speed},
                  {"pass_gain", &s.pass_gain},
                  {"dribble_pressure", &s.dribble_pressure},
                  {"dribble_angle", &s.dribble_angle},
                  {"dribble_speed", &s.dribble_speed},
                  {"goalie_depth", &s.goalie_depth},
                  {"goalie_intercept_horizon", &s.goalie_intercept_horizon}}});
}

std::vector<Group> registry(SimParams& p) {
  std::vector<Group> out;
  add_world_groups(p, out);
  add_rules_groups(p, out);
  add_perception_groups(p, out);
  add_play_groups(p, out);
  return out;
}

std::string where(const std::string& origin, const YAML::Mark& m) {
  if (m.is_null()) return origin + ":0:0";
  return origin + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

[[noreturn]] void fail(const std::string& origin, const YAML::Node& node, const std::string& key,
                       const std::string& reason) {
  throw SimParamsError(where(origin, node.Mark()) + ": " + key + ": " + reason);
}

std::string known_keys(const std::vector<Field>& fields, const std::vector<Group>* groups) {
  std::string out;
  for (const Field& f : fields) out += (out.empty() ? "" : ", ") + f.key;
  if (groups) {
    for (const Group& g : *groups) {
      if (!g.name.empty()) out += ", " + g.name;
    }
  }
  return out;
}

void read_value(const std::string& origin, const YAML::Node& node, const std::string& key,
                const Target& target) {
  if (!node.IsScalar()) fail(origin, node, key, "expected a scalar");
  const std::string& text = node.Scalar();
  if (bool* const* b = std::get_if<bool*>(&target)) {
    if (text == "true") {
      **b = true;
    } else if (text == "false") {
      **b = false;
    } else {
      fail(origin, node, key, "expected true or false, got '" + text + "'");
    }
    return;
  }
  if (int* const* i = std::get_if<int*>(&target)) {
    int v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size() || text.empty()) {
      fail(origin, node, key, "expected an integer, got '" + text + "'");
    }
    **i = v;
    return;
  }
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty() || !std::isfinite(v)) {
    fail(origin, node, key, "expected a finite number, got '" + text + "'");
  }
  *std::get<double*>(target) = v;
}

/// Reads the keys of `map` into `fields` (and, at the top level, the groups); returns the
/// position of every key read, by its path, for validate()'s messages.
void read_map(const std::string& origin, const YAML::Node& map, const std::string& prefix,
              const std::vector<Field>& fields, std::vector<Group>* groups,
              std::map<std::string, YAML::Mark>& marks) {
  std::set<std::string> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) fail(origin, kv.first, prefix, "keys must be strings");
    const std::string k = kv.first.Scalar();
    const std::string path = prefix.empty() ? k : prefix + "." + k;
    if (!seen.insert(k).second) fail(origin, kv.first, path, "duplicate key");
    marks[path] = kv.first.Mark();
    const auto field =
        std::find_if(fields.begin(), fields.end(), [&](const Field& f) { return f.key == k; });
    if (field != fields.end()) {
      read_value(origin, kv.second, path, field->target);
      continue;
    }
    const Group* group = nullptr;
    if (groups) {
      for (const Group& g : *groups) {
        if (!g.name.empty() && g.name == k) group = &g;
      }
    }
    if (!group) {
      fail(origin, kv.first, path, "unknown key (known: " + known_keys(fields, groups) + ")");
    }
    if (!kv.second.IsMap()) fail(origin, kv.second, path, "expected a mapping");
    read_map(origin, kv.second, path, group->fields, nullptr, marks);
  }
}

std::string number_text(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, ec == std::errc() ? end : buf);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

SimParams parse_sim_params(const std::string& text, const std::string& origin) {
  SimParams p;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw SimParamsError(where(origin, e.mark) + ": " + e.msg);
  }
  std::map<std::string, YAML::Mark> marks;
  if (root.IsNull()) return p;  // an empty file: the defaults
  if (!root.IsMap()) fail(origin, root, "<params>", "expected a mapping");
  std::vector<Group> groups = registry(p);
  read_map(origin, root, "", groups.front().fields, &groups, marks);
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    // "SimParams.kick.reach: ..." -> the position of that key if the file set it.
    const std::string msg = e.what();
    const std::string prefix = "SimParams.";
    std::string path = msg.rfind(prefix, 0) == 0 ? msg.substr(prefix.size()) : "";
    path = path.substr(0, path.find(':'));
    const auto it = marks.find(path);
    throw SimParamsError((it != marks.end() ? where(origin, it->second) : origin) + ": " + msg);
  }
  return p;
}

SimParams load_sim_params(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SimParamsError(path + ": cannot read the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_sim_params(ss.str(), path);
}

std::string sim_params_yaml(const SimParams& params) {
  SimParams copy = params;
  std::string out =
      "# tacit-sim simulator parameters (SimParams; docs/simulator.md lists each one and its\n"
      "# source). Every key is optional; unknown keys are refused.\n";
  for (const Group& g : registry(copy)) {
    const std::string indent = g.name.empty() ? "" : "  ";
    if (!g.name.empty()) out += g.name + ":\n";
    for (const Field& f : g.fields) {
      out += indent + f.key + ": ";
      if (const auto* d = std::get_if<double*>(&f.target)) out += number_text(**d);
      if (const auto* i = std::get_if<int*>(&f.target)) out += std::to_string(**i);
      if (const auto* b = std::get_if<bool*>(&f.target)) out += **b ? "true" : "false";
      out += "\n";
    }
  }
  return out;
}

}  // namespace tacit::soccer
