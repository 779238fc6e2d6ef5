#include "tacit/services/agent_params_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <vector>

#include "tacit/core/context.hpp"
#include "tacit/core/striker.hpp"
#include "tacit/core/tasks.hpp"

namespace tacit {
namespace {

constexpr const char* kNoKey = "<params>";

struct Field {
  std::string key;
  double* target;
};

struct Group {
  std::string name;     ///< empty: top level
  std::string comment;  ///< one line, written above the group
  std::vector<Field> fields;
  /// The validate() that covers this group's fields (throws std::invalid_argument).
  std::function<void(const AgentParams&)> check;
};

/// Every supported field, grouped (the one list the reader and the writer use). The top level
/// comes first; its check, AgentParams::validate(), covers everything and runs last.
std::vector<Group> registry(AgentParams& p) {
  StrikerParams& s = p.striker;
  TaskParams& t = p.coordination.tasks;
  ContextParams& c = p.coordination.context;
  std::vector<Group> out;
  out.push_back(
      {"",
       "sites of V; mode tacit: striker events, records, repair, commit delays (m, s)",
       {{"area_of_interest", &p.area_of_interest},
        {"min_site_confidence", &p.min_site_confidence},
        {"striker_min_interval", &p.striker_min_interval},
        {"records_pose_drift", &p.records_pose_drift},
        {"records_ball_drift", &p.records_ball_drift},
        {"max_record_age", &p.max_record_age},
        {"repair_after", &p.repair_after},
        {"repair_stagger", &p.repair_stagger},
        {"urgent_repair", &p.urgent_repair},
        {"urgent_relay", &p.urgent_relay},
        {"commit_delay", &p.commit_delay},
        {"commit_delay_per_loss", &p.commit_delay_per_loss},
        {"assumed_loss", &p.assumed_loss},
        {"striker_commit_delay", &p.striker_commit_delay},
        {"striker_commit_delay_per_loss", &p.striker_commit_delay_per_loss},
        {"striker_commit_delay_per_loss_squared", &p.striker_commit_delay_per_loss_squared},
        {"striker_out_delay", &p.striker_out_delay}},
       [](const AgentParams& a) { a.validate(); }});
  out.push_back({"striker",
                 "who plays the ball in mode tacit (StrikerParams, striker.hpp)",
                 {{"walk_speed", &s.walk_speed},
                  {"turn_speed", &s.turn_speed},
                  {"behind", &s.behind},
                  {"stay_bonus", &s.stay_bonus},
                  {"no_ball_penalty", &s.no_ball_penalty},
                  {"event_margin", &s.event_margin}},
                 [](const AgentParams& a) { a.striker.validate(); }});
  out.push_back(
      {"tasks",
       "where each role's target lies, m (TaskParams, tasks.hpp)",
       {{"field_margin", &t.field_margin},
        {"goalie_radius", &t.goalie_radius},
        {"striker_behind", &t.striker_behind},
        {"defender1_depth", &t.defender1_depth},
        {"defender2_depth", &t.defender2_depth},
        {"defender_min_depth", &t.defender_min_depth},
        {"defender_ball_gap", &t.defender_ball_gap},
        {"defender2_lateral", &t.defender2_lateral},
        {"jolly_ahead", &t.jolly_ahead},
        {"jolly_y", &t.jolly_y},
        {"libero_gap", &t.libero_gap},
        {"supporter_behind", &t.supporter_behind},
        {"supporter_lateral", &t.supporter_lateral},
        {"second_forward_ahead", &t.second_forward_ahead},
        {"second_forward_y", &t.second_forward_y},
        {"defend_depth_scale", &t.defend_depth_scale},
        {"defend_forward_scale", &t.defend_forward_scale},
        {"defend_jolly_gap", &t.defend_jolly_gap}},
       [](const AgentParams& a) { validate(a.coordination.tasks, a.coordination.field); }});
  out.push_back({"context",
                 "when the team attacks, defends or has lost the ball (ContextParams, context.hpp)",
                 {{"min_ball_confidence", &c.min_ball_confidence},
                  {"defend_x", &c.defend_x},
                  {"contest_x", &c.contest_x},
                  {"possession_margin", &c.possession_margin},
                  {"min_obstacle_confidence", &c.min_obstacle_confidence}},
                 [](const AgentParams& a) { validate(a.coordination.context); }});
  return out;
}

/// One value the document set: group and field index into registry(), its path and line.
struct Setting {
  std::size_t group = 0;
  std::size_t field = 0;
  std::string path;
  double value = 0.0;
  YAML::Mark mark;
};

std::string at(const YAML::Mark& m) {
  if (m.is_null()) return "";
  return " (line " + std::to_string(m.line + 1) + ", column " + std::to_string(m.column + 1) + ")";
}

std::string join_keys(const Group& g, const std::vector<Group>* groups) {
  std::string out;
  for (const Field& f : g.fields) out += (out.empty() ? "" : ", ") + f.key;
  if (groups) {
    for (const Group& other : *groups) {
      if (!other.name.empty()) out += ", " + other.name;
    }
  }
  return out;
}

class Reader {
 public:
  Reader(std::string source, std::vector<Group>& groups)
      : source_(std::move(source)), groups_(groups) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& reason) const {
    throw AgentParamsError(source_, key, reason + at(node.Mark()));
  }

  void read_group(const YAML::Node& map, std::size_t g, std::vector<Setting>& out) const {
    const Group& group = groups_[g];
    const bool top = group.name.empty();
    std::set<std::string> seen;
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) {
        fail(kv.first, top ? kNoKey : group.name, "keys must be strings");
      }
      const std::string k = kv.first.Scalar();
      const std::string path = top ? k : group.name + "." + k;
      if (!seen.insert(k).second) fail(kv.first, path, "duplicate key");
      const auto field = std::find_if(group.fields.begin(), group.fields.end(),
                                      [&](const Field& f) { return f.key == k; });
      if (field != group.fields.end()) {
        out.push_back({g, static_cast<std::size_t>(field - group.fields.begin()), path,
                       number(kv.second, path), kv.first.Mark()});
        continue;
      }
      const auto sub =
          top ? std::find_if(groups_.begin(), groups_.end(),
                             [&](const Group& o) { return !o.name.empty() && o.name == k; })
              : groups_.end();
      if (sub == groups_.end()) {
        fail(kv.first, path,
             "unknown key (known: " + join_keys(group, top ? &groups_ : nullptr) + ")");
      }
      if (!kv.second.IsMap()) fail(kv.second, path, "expected a mapping");
      read_group(kv.second, static_cast<std::size_t>(sub - groups_.begin()), out);
    }
  }

 private:
  double number(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(node, path, "expected a number");
    const std::string& text = node.Scalar();
    double v = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size() ||
        !std::isfinite(v)) {
      fail(node, path, "expected a finite number, got '" + text + "'");
    }
    return v;
  }

  std::string source_;
  std::vector<Group>& groups_;
};

std::vector<std::string> identifiers(const std::string& text) {
  std::vector<std::string> out;
  std::string word;
  for (char ch : text + " ") {
    const bool id = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                    (ch >= '0' && ch <= '9') || ch == '_';
    if (id) {
      word += ch;
    } else if (!word.empty()) {
      out.push_back(word);
      word.clear();
    }
  }
  return out;
}

/// The check of group `g` refused `result` with `message`: the AgentParamsError naming the key.
/// The key is the group's field the message names, else the first of the document's settings of
/// that group that alone (over `base`) fails the check, else the group.
[[noreturn]] void refuse(const std::string& source, const AgentParams& base, std::size_t g,
                         const std::vector<Setting>& settings, const std::string& message) {
  AgentParams probe = base;
  const std::vector<Group> groups = registry(probe);
  const Group& group = groups[g];
  const auto mark_of = [&](const std::string& path) {
    for (const Setting& s : settings) {
      if (s.path == path) return at(s.mark);
    }
    return std::string();
  };
  for (const std::string& word : identifiers(message)) {
    for (const Field& f : group.fields) {
      if (f.key != word) continue;
      const std::string path = group.name.empty() ? f.key : group.name + "." + f.key;
      std::string reason = message.substr(message.find(word) + word.size());
      reason.erase(0, reason.find_first_not_of(" :"));
      throw AgentParamsError(source, path, (reason.empty() ? message : reason) + mark_of(path));
    }
  }
  for (const Setting& s : settings) {
    if (s.group != g) continue;
    AgentParams single = base;
    *registry(single)[g].fields[s.field].target = s.value;
    try {
      group.check(single);
    } catch (const std::invalid_argument&) {
      throw AgentParamsError(source, s.path, message + at(s.mark));
    }
  }
  throw AgentParamsError(source, group.name.empty() ? kNoKey : group.name, message);
}

std::string number_text(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, ec == std::errc() ? end : buf);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

AgentParamsError::AgentParamsError(const std::string& source, const std::string& key,
                                   const std::string& reason)
    : std::runtime_error("agent params " + source + ": " + key + ": " + reason), key_(key) {}

AgentParams agent_params_from_yaml(const std::string& text, const std::string& source_name,
                                   const AgentParams& base) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw AgentParamsError(source_name, kNoKey, "YAML syntax: " + e.msg + at(e.mark));
  }
  if (root.IsNull()) return base;  // an empty document: the base
  AgentParams p = base;
  std::vector<Group> groups = registry(p);
  const Reader reader(source_name, groups);
  if (!root.IsMap()) reader.fail(root, kNoKey, "expected a mapping at the top level");
  std::vector<Setting> settings;
  reader.read_group(root, 0, settings);
  for (const Setting& s : settings) *groups[s.group].fields[s.field].target = s.value;
  // The groups' own checks first (they name their fields), AgentParams::validate() last.
  for (std::size_t g = 1; g <= groups.size(); ++g) {
    const std::size_t i = g % groups.size();
    try {
      groups[i].check(p);
    } catch (const std::invalid_argument& e) {
      refuse(source_name, base, i, settings, e.what());
    }
  }
  return p;
}

AgentParams load_agent_params_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw AgentParamsError(path, kNoKey, "cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw AgentParamsError(path, kNoKey, "cannot read the file");
  return agent_params_from_yaml(ss.str(), path);
}

std::string agent_params_yaml(const AgentParams& params) {
  AgentParams copy = params;
  std::string out =
      "# tacit agent parameters (AgentParams, team_agent.hpp; docs/simulator.md). Every key is\n"
      "# optional (an absent key keeps the default); unknown keys are refused.\n";
  for (const Group& g : registry(copy)) {
    const std::string indent = g.name.empty() ? "" : "  ";
    out += "# " + g.comment + "\n";
    if (!g.name.empty()) out += g.name + ":\n";
    for (const Field& f : g.fields) out += indent + f.key + ": " + number_text(*f.target) + "\n";
  }
  return out;
}

}  // namespace tacit
