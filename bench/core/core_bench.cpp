#include "core_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>

#include "core_scene.hpp"
#include "tacit/core/codec.hpp"
#include "tacit/core/coordinate.hpp"
#include "tacit/core/elvd.hpp"
#include "tacit/core/local_model.hpp"
#include "tacit/core/point_voronoi.hpp"
#include "tacit/core/team_agent.hpp"
#include "tacit/core/teammate_model.hpp"
#include "tacit/core/world_merge.hpp"

namespace tacit::bench {

namespace {

constexpr double kTickPeriod = 0.1;            // s of match time per tick
constexpr std::size_t kObservedObstacles = 4;  // Ψ: "a few obstacles"
constexpr int kEventPeriodTicks = 10;          // each teammate sends every 10th tick (staggered)
constexpr int kMaxAgentTeam = 20;              // AgentConfig.team_size limit
constexpr double kAreaOfInterest = 1.0;        // m, as AgentParams' default

// Stage keys, in report order.
const std::vector<std::string> kStages{"psi",
                                       "delta",
                                       "merge",
                                       "v_pvd",
                                       "v_elvd",
                                       "v_elvd_certified",
                                       "v_elvd_traced",
                                       "coord_greedy_pvd",
                                       "coord_greedy_elvd",
                                       "coord_hungarian_elvd",
                                       "codec",
                                       "pipeline_pvd",
                                       "pipeline_elvd",
                                       "tick_pvd",
                                       "tick_elvd"};

using Clock = std::chrono::steady_clock;

template <class F>
std::int64_t timed(F&& f) {
  const auto t0 = Clock::now();
  f();
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
}

std::string label_of(int n) {
  return n == 7 ? "7v7" : std::to_string(n) + "+" + std::to_string(n);
}

std::string read_load() {
  std::ifstream in("/proc/loadavg");
  std::string line;
  std::getline(in, line);
  return line;
}

AgentConfig agent_config(int team_size, CoordinationMode mode, const Pose2& pose) {
  AgentConfig c;
  c.robot = 1;
  c.team_size = team_size;
  c.mode = mode;
  c.initial_pose = pose;
  return c;
}

/// Runs one scene: `warmup` unmeasured ticks, then `ticks` measured ones.
SceneReport run_scene(int n, std::size_t ticks, std::uint64_t seed) {
  const Scene scene = make_scene(n, n, seed);
  Rng noise(seed ^ 0x9E3779B97F4A7C15ULL);
  Rng psi_rng(seed + 1);
  LocalModelParams lm_params;
  LocalModelEstimator estimator(1, lm_params, scene.team.front(), psi_rng);
  const TeammateModelParams tm_params;
  const MergeParams merge_params;
  const CoordinationParams coord_params;
  const Bounds bounds = Bounds::of_field(scene.field);

  std::vector<TeammateModel> teammates;
  for (RobotId j = 2; j <= n; ++j) teammates.push_back(make_teammate_model(j));

  std::vector<AsymmetricSite> elvd_sites;  // the scene's opponents as V's sites (exactly n)
  std::vector<Vec2> pvd_sites;
  for (const Opponent& o : scene.opponents) {
    elvd_sites.push_back({o.position, Vec2::from_polar(1.0, o.heading), kAreaOfInterest});
    pvd_sites.push_back(o.position);
  }
  ElvdOptions untraced;
  untraced.mode = ElvdMode::seeds;
  const ElvdOptions traced;  // ElvdMode::traced by default
  ElvdOptions certified;     // the seeds completed by the parity certificate
  certified.mode = ElvdMode::certified;

  std::optional<TeamAgent> agent_pvd, agent_elvd;
  if (n <= kMaxAgentTeam) {
    agent_pvd.emplace(agent_config(n, CoordinationMode::event_vd, scene.team.front()), seed + 2);
    agent_elvd.emplace(agent_config(n, CoordinationMode::event_elvd, scene.team.front()), seed + 2);
  }
  PersistenceState persist_gp, persist_ge, persist_he;

  SceneReport report;
  report.label = label_of(n);
  report.agents = n;
  report.opponents = n;
  report.has_tick = agent_pvd.has_value();
  std::map<std::string, std::vector<std::int64_t>> samples;

  const std::size_t warmup = std::max<std::size_t>(3, ticks / 10);
  for (std::size_t k = 0; k < warmup + ticks; ++k) {
    const bool measured = k >= warmup;
    const double now = static_cast<double>(k + 1) * kTickPeriod;
    // Untimed inputs of this tick: the frame and the teammates' events.
    const PerceptionFrame frame = observer_frame(scene, now, kObservedObstacles, noise);
    std::vector<std::optional<TeamEvent>> events(teammates.size());
    for (std::size_t s = 0; s < teammates.size(); ++s) {
      const RobotId j = teammates[s].robot;
      if ((static_cast<int>(k) + j) % kEventPeriodTicks == 0)
        events[s] = robot_event(scene, j, now, noise);
    }
    std::map<std::string, std::int64_t> t;

    LocalModel lm;
    t["psi"] = timed([&] { lm = estimator.update(frame, psi_rng); });
    t["delta"] = timed([&] {
      for (std::size_t s = 0; s < teammates.size(); ++s)
        teammates[s] = update_teammate_model(teammates[s], events[s] ? &*events[s] : nullptr, now,
                                             TeammatePrediction{}, tm_params);
    });
    DistributedWorldModel dwm;
    t["merge"] = timed([&] { dwm = merge_world_model(lm, teammates, merge_params); });
    PointVoronoi pvd;
    Elvd elvd, elvd_traced, elvd_certified;
    // Each variant of V runs right after f, as V does in a tick: f is run again (untimed) before
    // every variant but the first. Run one after the other, a variant found the caches and branch
    // predictors its predecessor left (the certified ELVD after the seeds-only one, whose work it
    // repeats, took 4 % less time than after f at 100+100; the point Voronoi after an ELVD 7 %
    // less).
    auto v_after_f = [&](auto&& v) {
      (void)merge_world_model(lm, teammates, merge_params);
      return timed(v);
    };
    t["v_pvd"] = timed([&] { pvd = point_voronoi(pvd_sites, bounds); });
    t["v_elvd"] = v_after_f([&] { elvd = elliptical_line_voronoi(elvd_sites, bounds, untraced); });
    t["v_elvd_certified"] =
        v_after_f([&] { elvd_certified = elliptical_line_voronoi(elvd_sites, bounds, certified); });
    t["v_elvd_traced"] =
        v_after_f([&] { elvd_traced = elliptical_line_voronoi(elvd_sites, bounds, traced); });
    const std::vector<AsymmetricSite> pvd_w_sites = [&] {
      std::vector<AsymmetricSite> s;
      for (Vec2 p : pvd_sites) s.push_back({p, {}, 0.0});
      return s;
    }();
    TeamAssignment a;
    t["coord_greedy_pvd"] = timed([&] {
      a = coordinate(dwm, pvd.nodes, pvd_w_sites, coord_params, persist_gp, now, Method::greedy);
    });
    persist_gp = a.persistence;
    t["coord_greedy_elvd"] = timed([&] {
      a = coordinate(dwm, elvd_certified.nodes, elvd_sites, coord_params, persist_ge, now,
                     Method::greedy);
    });
    persist_ge = a.persistence;
    t["coord_hungarian_elvd"] = timed([&] {
      a = coordinate(dwm, elvd_certified.nodes, elvd_sites, coord_params, persist_he, now,
                     Method::optimal);
    });
    persist_he = a.persistence;
    const TeamEvent own = robot_event(scene, 1, now, noise);
    DecodeResult decoded;
    t["codec"] = timed([&] {
      const std::vector<std::uint8_t> bytes = encode_event(own);
      decoded = decode_event(bytes);
    });
    if (!decoded.ok()) throw std::runtime_error("codec round trip failed in the benchmark");
    // Whole chain per tick = the sum of its stages in this tick.
    t["pipeline_pvd"] =
        t["psi"] + t["delta"] + t["merge"] + t["v_pvd"] + t["coord_greedy_pvd"] + t["codec"];
    t["pipeline_elvd"] = t["psi"] + t["delta"] + t["merge"] + t["v_elvd_certified"] +
                         t["coord_greedy_elvd"] + t["codec"];

    for (std::optional<TeamAgent>* agent : {&agent_pvd, &agent_elvd}) {
      if (!agent->has_value()) continue;
      TeamAgent& ag = **agent;
      for (const std::optional<TeamEvent>& e : events)
        if (e) ag.on_event(*e);
      AgentOutput out;
      const std::int64_t ns = timed([&] { out = ag.tick(now, frame, GameState::playing, 0); });
      t[agent == &agent_pvd ? "tick_pvd" : "tick_elvd"] = ns;
      if (out.event_to_send) ag.on_event_sent(*out.event_to_send, true, now);
    }

    if (!elvd_certified.complete) ++report.elvd_incomplete;
    if (!measured) continue;
    for (const auto& [name, ns] : t) samples[name].push_back(ns);
    report.dwm_obstacles = dwm.obstacles.size();
    report.pvd_nodes = pvd.nodes.size();
    report.elvd_nodes = elvd_certified.nodes.size();
  }
  for (const std::string& name : kStages) {
    auto it = samples.find(name);
    if (it == samples.end()) continue;
    report.stages.push_back({name, summarize(it->second)});
  }
  return report;
}

double us(double ns) {
  return ns / 1000.0;
}

double ratio(const SceneReport& s, const std::string& num, const std::string& den) {
  return s.median(num) / s.median(den);
}

/// The per-scene ratios: {key, numerator stage, denominator stage}.
struct RatioDef {
  const char* key;
  const char* num;
  const char* den;
};
const std::vector<RatioDef> kRatios{
    {"v_elvd_over_pvd", "v_elvd", "v_pvd"},
    {"v_elvd_certified_over_pvd", "v_elvd_certified", "v_pvd"},
    {"v_elvd_traced_over_untraced", "v_elvd_traced", "v_elvd"},
    {"coord_hungarian_over_greedy", "coord_hungarian_elvd", "coord_greedy_elvd"},
    {"pipeline_elvd_over_pvd", "pipeline_elvd", "pipeline_pvd"},
    {"tick_elvd_over_pvd", "tick_elvd", "tick_pvd"},
};

struct Target {
  std::string name;
  std::string figure;  ///< what was compared
  double value = 0;    ///< as measured
  double limit = 0;
  bool measured = false;
  bool met = false;
};

const SceneReport* find_scene(const CoreBenchReport& r, int n) {
  for (const SceneReport& s : r.scenes)
    if (s.agents == n) return &s;
  return nullptr;
}

std::vector<Target> targets(const CoreBenchReport& r) {
  std::vector<Target> out;
  {
    Target t{"7v7 whole pipeline (TeamAgent::tick, ELVD) median <= 500 us",
             "7v7 tick_elvd median (us)",
             0,
             500,
             false,
             false};
    if (const SceneReport* s = find_scene(r, 7); s && s->has("tick_elvd")) {
      t.value = us(s->median("tick_elvd"));
      t.measured = true;
      t.met = t.value <= t.limit;
    }
    out.push_back(t);
  }
  {
    // The certified ELVD: the mode TeamAgent runs (the seeds alone miss nodes).
    Target t{"ELVD <= 5x PVD (V stage, certified ELVD, every scene)",
             "largest v_elvd_certified / v_pvd median ratio",
             0,
             5,
             false,
             false};
    for (const SceneReport& s : r.scenes) {
      t.value = std::max(t.value, ratio(s, "v_elvd_certified", "v_pvd"));
      t.measured = true;
    }
    t.met = t.measured && t.value <= t.limit;
    out.push_back(t);
  }
  {
    Target t{"100+100 pipeline (ELVD) median <= 10 ms",
             "100+100 pipeline_elvd median (ms)",
             0,
             10,
             false,
             false};
    if (const SceneReport* s = find_scene(r, 100)) {
      t.value = s->median("pipeline_elvd") / 1e6;
      t.measured = true;
      t.met = t.value <= t.limit;
    }
    out.push_back(t);
  }
  return out;
}

}  // namespace

double SceneReport::median(const std::string& stage) const {
  for (const StageTiming& s : stages)
    if (s.name == stage) return s.time.median_ns;
  throw std::out_of_range("no stage " + stage + " in scene " + label);
}

bool SceneReport::has(const std::string& stage) const {
  return std::any_of(stages.begin(), stages.end(),
                     [&](const StageTiming& s) { return s.name == stage; });
}

CoreBenchReport run_core_bench(const CoreBenchOptions& options) {
  if (options.ticks == 0) throw std::invalid_argument("--ticks must be >= 1");
  if (options.sizes.empty()) throw std::invalid_argument("no scene sizes");
  for (int n : options.sizes)
    if (n < 2) throw std::invalid_argument("scene size " + std::to_string(n) + " < 2");
  CoreBenchReport report;
  report.options = options;
  for (int n : options.sizes)
    report.scenes.push_back(run_scene(n, options.ticks, options.seed + static_cast<unsigned>(n)));
  report.load = read_load();
  return report;
}

nlohmann::ordered_json report_json(const CoreBenchReport& r) {
  nlohmann::ordered_json j;
  j["bench"] = "core";
  j["ticks"] = r.options.ticks;
  j["seed"] = r.options.seed;
  j["loadavg"] = r.load;
  j["scenes"] = nlohmann::ordered_json::array();
  const SceneReport* base = r.scenes.empty() ? nullptr : &r.scenes.front();
  for (const SceneReport& s : r.scenes) {
    nlohmann::ordered_json js;
    js["label"] = s.label;
    js["agents"] = s.agents;
    js["opponents"] = s.opponents;
    js["dwm_obstacles"] = s.dwm_obstacles;
    js["pvd_nodes"] = s.pvd_nodes;
    js["elvd_nodes"] = s.elvd_nodes;
    js["elvd_incomplete_ticks"] = s.elvd_incomplete;
    js["team_agent_tick"] = s.has_tick;
    nlohmann::ordered_json stages;
    for (const StageTiming& st : s.stages)
      stages[st.name] = {{"median_us", us(st.time.median_ns)},
                         {"p99_us", us(st.time.p99_ns)},
                         {"count", st.time.count}};
    js["stages"] = stages;
    nlohmann::ordered_json ratios;
    for (const RatioDef& d : kRatios)
      if (s.has(d.num) && s.has(d.den)) ratios[d.key] = ratio(s, d.num, d.den);
    js["ratios"] = ratios;
    nlohmann::ordered_json scaling;
    for (const StageTiming& st : s.stages)
      if (base->has(st.name)) scaling[st.name] = st.time.median_ns / base->median(st.name);
    js["scaling_vs_" + base->label] = scaling;
    j["scenes"].push_back(js);
  }
  j["targets"] = nlohmann::ordered_json::array();
  for (const Target& t : targets(r))
    j["targets"].push_back({{"name", t.name},
                            {"figure", t.figure},
                            {"value", t.value},
                            {"limit", t.limit},
                            {"measured", t.measured},
                            {"met", t.met}});
  return j;
}

std::string format_report(const CoreBenchReport& r) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "tacit-bench core: %zu ticks per scene, seed %llu, load %s\n",
                r.options.ticks, static_cast<unsigned long long>(r.options.seed), r.load.c_str());
  out += line;
  const SceneReport* base = r.scenes.empty() ? nullptr : &r.scenes.front();
  for (const SceneReport& s : r.scenes) {
    std::snprintf(
        line, sizeof line,
        "\n%s: %d agents, %d opponents; DWM obstacles %zu, PVD nodes %zu, ELVD nodes %zu, "
        "ELVD incomplete ticks %zu\n",
        s.label.c_str(), s.agents, s.opponents, s.dwm_obstacles, s.pvd_nodes, s.elvd_nodes,
        s.elvd_incomplete);
    out += line;
    std::snprintf(line, sizeof line, "  %-22s %12s %12s %14s\n", "stage", "median us", "p99 us",
                  ("x " + base->label).c_str());
    out += line;
    for (const StageTiming& st : s.stages) {
      const double scale = base->has(st.name) ? st.time.median_ns / base->median(st.name) : 0.0;
      std::snprintf(line, sizeof line, "  %-22s %12.1f %12.1f %14.2f\n", st.name.c_str(),
                    us(st.time.median_ns), us(st.time.p99_ns), scale);
      out += line;
    }
    for (const RatioDef& d : kRatios) {
      if (!s.has(d.num) || !s.has(d.den)) continue;
      std::snprintf(line, sizeof line, "  ratio %-28s %8.2f\n", d.key, ratio(s, d.num, d.den));
      out += line;
    }
  }
  out += "\ntargets:\n";
  for (const Target& t : targets(r)) {
    if (!t.measured)
      std::snprintf(line, sizeof line, "  %-62s not measured\n", t.name.c_str());
    else
      std::snprintf(line, sizeof line, "  %-62s %s (%s = %.2f)\n", t.name.c_str(),
                    t.met ? "met" : "NOT met", t.figure.c_str(), t.value);
    out += line;
  }
  return out;
}

std::string format_markdown(const CoreBenchReport& r) {
  std::string out;
  char cell[128];
  auto row = [&out](const std::vector<std::string>& cells) {
    out += "|";
    for (const std::string& c : cells) out += " " + c + " |";
    out += "\n";
  };
  std::vector<std::string> head{"stage"};
  std::vector<std::string> rule{"---"};
  for (const SceneReport& s : r.scenes) {
    head.push_back(s.label);
    rule.push_back("---:");
  }
  const bool scaled = r.scenes.size() > 1;
  if (scaled) {
    head.push_back(r.scenes.back().label + " ÷ " + r.scenes.front().label);
    rule.push_back("---:");
  }
  // The load average over 1, 5 and 15 minutes (the first three fields of /proc/loadavg).
  std::string load = r.load;
  for (int fields = 0, i = 0; i < static_cast<int>(load.size()); ++i)
    if (load[i] == ' ' && ++fields == 3) load.resize(i);
  std::snprintf(cell, sizeof cell, "%zu measured ticks per scene, seed %llu, load average %s.",
                r.options.ticks, static_cast<unsigned long long>(r.options.seed), load.c_str());
  out += std::string("Median (p99) per tick in µs; ") + cell + "\n\n";
  row(head);
  row(rule);
  std::vector<std::string> names;
  for (const SceneReport& s : r.scenes)
    for (const StageTiming& st : s.stages)
      if (std::find(names.begin(), names.end(), st.name) == names.end()) names.push_back(st.name);
  for (const std::string& name : names) {
    std::vector<std::string> cells{"`" + name + "`"};
    for (const SceneReport& s : r.scenes) {
      const auto it = std::find_if(s.stages.begin(), s.stages.end(),
                                   [&](const StageTiming& st) { return st.name == name; });
      if (it == s.stages.end()) {
        cells.push_back("—");
        continue;
      }
      std::snprintf(cell, sizeof cell, "%.1f (%.0f)", us(it->time.median_ns), us(it->time.p99_ns));
      cells.push_back(cell);
    }
    if (scaled) {
      const SceneReport& a = r.scenes.front();
      const SceneReport& b = r.scenes.back();
      if (a.has(name) && b.has(name)) {
        std::snprintf(cell, sizeof cell, "%.1f", b.median(name) / a.median(name));
        cells.push_back(cell);
      } else {
        cells.push_back("");
      }
    }
    row(cells);
  }
  out += "\nRatios of medians, same run:\n\n";
  head[0] = "ratio";
  if (scaled) {
    head.pop_back();
    rule.pop_back();
  }
  row(head);
  row(rule);
  for (const RatioDef& d : kRatios) {
    std::vector<std::string> cells{std::string("`") + d.num + "` ÷ `" + d.den + "`"};
    bool any = false;
    for (const SceneReport& s : r.scenes) {
      if (!s.has(d.num) || !s.has(d.den)) {
        cells.push_back("—");
        continue;
      }
      std::snprintf(cell, sizeof cell, "%.2f", ratio(s, d.num, d.den));
      cells.push_back(cell);
      any = true;
    }
    if (any) row(cells);
  }
  out += "\nTargets:\n\n";
  row({"target", "figure", "value", "result"});
  row({"---", "---", "---:", "---"});
  for (const Target& t : targets(r)) {
    std::snprintf(cell, sizeof cell, "%.2f", t.value);
    row({t.name, t.figure, t.measured ? std::string(cell) : std::string("—"),
         !t.measured ? "not measured"
         : t.met     ? "**met**"
                     : "**not met**"});
  }
  return out;
}

}  // namespace tacit::bench
