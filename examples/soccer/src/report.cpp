#include "tacit/soccer/report.hpp"

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <stdexcept>

#include "tacit/soccer/svg.hpp"

namespace tacit::soccer {

MeanCi mean_ci95(std::span<const double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) throw std::invalid_argument("mean_ci95: non-finite value");
  }
  MeanCi r;
  if (values.empty()) return r;
  const double k = static_cast<double>(values.size());
  double sum = 0.0;
  for (double v : values) sum += v;
  r.mean = sum / k;
  if (values.size() < 2) return r;
  double ss = 0.0;
  for (double v : values) ss += (v - r.mean) * (v - r.mean);
  const double s = std::sqrt(ss / (k - 1.0));
  const boost::math::students_t dist(k - 1.0);
  r.ci95 = boost::math::quantile(dist, 0.975) * s / std::sqrt(k);
  return r;
}

const std::array<Role, kRoleCount>& report_roles() {
  static constexpr std::array<Role, kRoleCount> kOrder = {
      Role::striker, Role::defender1, Role::jolly, Role::defender2,
      Role::libero,  Role::supporter, Role::goalie};
  return kOrder;
}

ModeSummary summarize(const std::string& mode, std::span<const MatchResult> results) {
  if (results.empty()) throw std::invalid_argument("summarize: no matches for mode " + mode);
  ModeSummary s;
  s.mode = mode;
  s.matches = static_cast<int>(results.size());
  std::vector<double> v(results.size());
  for (std::size_t k = 0; k < kRoleCount; ++k) {
    for (std::size_t i = 0; i < results.size(); ++i) v[i] = results[i].roles.overlap_s_per_min[k];
    s.overlap[k] = mean_ci95(v);
  }
  for (std::size_t i = 0; i < results.size(); ++i) v[i] = results[i].roles.overlap_total_s_per_min;
  s.overlap_total = mean_ci95(v);
  double packets = 0.0, agreement = 0.0, nearest = 0.0, gf = 0.0, ga = 0.0, not_one = 0.0,
         differ = 0.0, split = 0.0, sf = 0.0, sa = 0.0;
  int windows = 0, split_windows = 0;
  for (const MatchResult& r : results) {
    not_one += r.roles.strikers_not_one;
    s.striker_split += r.roles.striker_split;
    s.team_silence += r.roles.team_silence;
    windows += r.roles.windows;
    split_windows += r.roles.split_windows;
    if (r.roles.inputs_known_seconds > 0.0) s.has_inputs = true;
    differ += r.roles.inputs_differ;
    split += r.roles.split_given_differ;
    packets += static_cast<double>(r.packets_sent);
    s.packets_max = std::max(s.packets_max, r.packets_sent);
    agreement += r.roles.agreement;
    nearest += r.roles.nearest_is_striker;
    gf += r.goals_for;
    ga += r.goals_against;
    sf += r.shots_for;
    sa += r.shots_against;
    const ShotOutcomes& o = r.shots_against_outcomes;
    ShotOutcomeMeans& m = s.shot_outcomes;
    m.goal += o.goal;
    for (std::size_t i = 0; i < o.stopped_by.size(); ++i) m.stopped_by[i] += o.stopped_by[i];
    m.played_by_opponent += o.played_by_opponent;
    m.out += o.out;
    m.rolled_dead += o.rolled_dead;
    m.interrupted += o.interrupted;
  }
  const double k = static_cast<double>(results.size());
  s.packets_mean = packets / k;
  s.agreement = agreement / k;
  s.nearest_is_striker = nearest / k;
  s.strikers_not_one = not_one / k;
  s.striker_split /= k;
  s.team_silence /= k;
  s.split_windows = windows > 0 ? static_cast<double>(split_windows) / windows : 0.0;
  s.inputs_differ = differ / k;
  s.split_given_differ = split / k;
  s.goals_for = gf / k;
  s.goals_against = ga / k;
  s.shots_for = sf / k;
  s.shots_against = sa / k;
  ShotOutcomeMeans& m = s.shot_outcomes;
  for (double* v : {&m.goal, &m.played_by_opponent, &m.out, &m.rolled_dead, &m.interrupted})
    *v /= k;
  for (double& v : m.stopped_by) v /= k;
  return s;
}

nlohmann::ordered_json results_json(const nlohmann::json& config,
                                    std::span<const ModeSummary> modes) {
  using ojson = nlohmann::ordered_json;
  ojson doc;
  doc["config"] = ojson::parse(config.dump());
  ojson m = ojson::object();
  std::set<std::string> seen;
  for (const ModeSummary& s : modes) {
    if (!seen.insert(s.mode).second) {
      throw std::invalid_argument("results_json: mode '" + s.mode + "' appears twice");
    }
    ojson roles = ojson::object();
    for (Role r : report_roles()) {
      const MeanCi& c = s.overlap[static_cast<std::size_t>(r)];
      ojson entry;
      entry["overlap_s_per_min"] = c.mean;
      entry["ci95"] = c.ci95;
      roles[std::string(tacit::to_string(r))] = entry;
    }
    ojson packets;
    packets["mean"] = s.packets_mean;
    packets["max"] = s.packets_max;
    ojson mode;
    mode["matches"] = s.matches;
    mode["roles"] = roles;
    mode["overlap_total_s_per_min"] = s.overlap_total.mean;
    mode["packets_per_team"] = packets;
    mode["agreement"] = s.agreement;
    mode["nearest_is_striker"] = s.nearest_is_striker;
    mode["strikers_not_one"] = s.strikers_not_one;
    mode["striker_split"] = s.striker_split;
    mode["split_windows"] = s.split_windows;
    mode["team_silence"] = s.team_silence;
    if (s.has_inputs) {
      ojson inputs;
      inputs["differ"] = s.inputs_differ;
      inputs["split_given_differ"] = s.split_given_differ;
      mode["inputs"] = inputs;
    } else {
      mode["inputs"] = nullptr;
    }
    mode["goals_for"] = s.goals_for;
    mode["goals_against"] = s.goals_against;
    mode["shots_for"] = s.shots_for;
    mode["shots_against"] = s.shots_against;
    const ShotOutcomeMeans& so = s.shot_outcomes;
    ojson stopped = ojson::object();
    for (Role r : report_roles())
      stopped[std::string(tacit::to_string(r))] = so.stopped_by[static_cast<std::size_t>(r)];
    stopped["no_role"] = so.stopped_by[kRoleCount];
    ojson outcomes;
    outcomes["goal"] = so.goal;
    outcomes["stopped_by"] = stopped;
    outcomes["played_by_opponent"] = so.played_by_opponent;
    outcomes["out"] = so.out;
    outcomes["rolled_dead"] = so.rolled_dead;
    outcomes["interrupted"] = so.interrupted;
    mode["shots_against_outcomes"] = outcomes;
    m[s.mode] = mode;
  }
  doc["modes"] = m;
  return doc;
}

namespace {

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

std::string results_markdown(std::span<const ModeSummary> modes, const std::string& title) {
  std::string md = "# " + title + "\n\n";
  md += "Role overlap in seconds per minute of play (mean ± 95 % CI half-width, Student t).\n\n";
  md += "| role |";
  for (const ModeSummary& s : modes) md += " " + s.mode + " |";
  md += "\n|---|";
  for (std::size_t i = 0; i < modes.size(); ++i) md += "---:|";
  md += "\n";
  for (Role r : report_roles()) {
    md += "| " + std::string(tacit::to_string(r)) + " |";
    for (const ModeSummary& s : modes) {
      const MeanCi& c = s.overlap[static_cast<std::size_t>(r)];
      md += " " + fixed(c.mean, 3) + " ± " + fixed(c.ci95, 3) + " |";
    }
    md += "\n";
  }
  auto row = [&](const std::string& name, auto cell) {
    md += "| " + name + " |";
    for (const ModeSummary& s : modes) md += " " + cell(s) + " |";
    md += "\n";
  };
  row("**total**", [](const ModeSummary& s) {
    return fixed(s.overlap_total.mean, 3) + " ± " + fixed(s.overlap_total.ci95, 3);
  });
  row("packets per team (mean / max)", [](const ModeSummary& s) {
    return fixed(s.packets_mean, 1) + " / " + std::to_string(s.packets_max);
  });
  row("agreement", [](const ModeSummary& s) { return fixed(s.agreement, 3); });
  row("nearest is striker", [](const ModeSummary& s) { return fixed(s.nearest_is_striker, 3); });
  row("strikers ≠ 1", [](const ModeSummary& s) { return fixed(s.strikers_not_one, 3); });
  row("striker split", [](const ModeSummary& s) { return fixed(s.striker_split, 3); });
  row("10 s windows below 0.9 agreement",
      [](const ModeSummary& s) { return fixed(s.split_windows, 3); });
  row("inputs differ / split when they differ", [](const ModeSummary& s) {
    return s.has_inputs ? fixed(s.inputs_differ, 3) + " / " + fixed(s.split_given_differ, 3)
                        : std::string("–");
  });
  row("goals for / against (per match)", [](const ModeSummary& s) {
    return fixed(s.goals_for, 2) + " / " + fixed(s.goals_against, 2);
  });
  row("shots on target for / against (per match)", [](const ModeSummary& s) {
    return fixed(s.shots_for, 2) + " / " + fixed(s.shots_against, 2);
  });
  row("shots against: in goal / stopped by the keeper / by the others", [](const ModeSummary& s) {
    const ShotOutcomeMeans& o = s.shot_outcomes;
    double field = 0.0;
    for (std::size_t i = 0; i < o.stopped_by.size(); ++i)
      if (i != static_cast<std::size_t>(Role::goalie)) field += o.stopped_by[i];
    return fixed(o.goal, 2) + " / " +
           fixed(o.stopped_by[static_cast<std::size_t>(Role::goalie)], 2) + " / " + fixed(field, 2);
  });
  row("matches", [](const ModeSummary& s) { return std::to_string(s.matches); });
  return md;
}

std::string overlap_svg(std::span<const ModeSummary> modes, const std::string& title) {
  if (modes.empty()) throw std::invalid_argument("overlap_svg: no modes");
  const double width = 960, height = 540;
  const double left = 80, right = 30, top = 60, bottom = 110;
  const double pw = width - left - right, ph = height - top - bottom;
  double ymax = 0.0;
  for (const ModeSummary& s : modes) {
    for (const MeanCi& c : s.overlap) ymax = std::max(ymax, c.mean + c.ci95);
  }
  if (!(ymax > 0.0)) ymax = 1.0;
  const double step = nice_tick_step(ymax, 5);
  const double top_value = std::ceil(ymax / step - 1e-9) * step;
  auto y_of = [&](double v) { return top + ph - ph * std::clamp(v / top_value, 0.0, 1.0); };

  SvgWriter svg(width, height);
  svg.text(width / 2, 32, title, 18, "middle", R"(font-weight="bold")");
  // Grid and y ticks.
  for (double v = 0.0; v <= top_value + 1e-9; v += step) {
    const double y = y_of(v);
    svg.line(left, y, left + pw, y, R"(stroke="#dddddd" stroke-width="1")");
    svg.line(left - 6, y, left, y, R"(stroke="black" stroke-width="1")");
    svg.text(left - 10, y + 4, svg_number(v, 3), 12, "end");
  }
  svg.line(left, top, left, top + ph, R"(stroke="black" stroke-width="1.5")");
  svg.line(left, top + ph, left + pw, top + ph, R"(stroke="black" stroke-width="1.5")");
  svg.text(22, top + ph / 2, "role overlap (s per minute of play)", 14, "middle",
           "transform=\"rotate(-90 22 " + svg_number(top + ph / 2) + ")\"");
  svg.text(left + pw / 2, top + ph + 45, "role", 14, "middle");

  const auto& roles = report_roles();
  const double group = pw / static_cast<double>(roles.size());
  const double bar = group * 0.8 / static_cast<double>(modes.size());
  for (std::size_t g = 0; g < roles.size(); ++g) {
    const double gx = left + group * static_cast<double>(g);
    const double cx = gx + group / 2;
    svg.line(cx, top + ph, cx, top + ph + 6, R"(stroke="black" stroke-width="1")");
    svg.text(cx, top + ph + 22, std::string(tacit::to_string(roles[g])), 13, "middle");
    for (std::size_t m = 0; m < modes.size(); ++m) {
      const MeanCi& c = modes[m].overlap[static_cast<std::size_t>(roles[g])];
      const double x = gx + group * 0.1 + bar * static_cast<double>(m);
      const double y = y_of(c.mean);
      svg.rect(x, y, bar * 0.92, top + ph - y,
               "fill=\"" + std::string(kSeriesPalette[m % kSeriesPalette.size()]) + "\"");
      if (c.ci95 > 0.0) {
        const double bx = x + bar * 0.46;
        const double y0 = y_of(c.mean - c.ci95), y1 = y_of(c.mean + c.ci95);
        const char* st = R"(stroke="black" stroke-width="1.2")";
        svg.line(bx, y0, bx, y1, st);
        svg.line(bx - bar * 0.2, y0, bx + bar * 0.2, y0, st);
        svg.line(bx - bar * 0.2, y1, bx + bar * 0.2, y1, st);
      }
    }
  }
  // Legend below the axis label.
  double lx = left;
  const double ly = height - 30;
  for (std::size_t m = 0; m < modes.size(); ++m) {
    svg.rect(lx, ly - 12, 14, 14,
             "fill=\"" + std::string(kSeriesPalette[m % kSeriesPalette.size()]) + "\"");
    const std::string label = modes[m].mode + " (K=" + std::to_string(modes[m].matches) + ")";
    svg.text(lx + 20, ly, label, 13, "start");
    lx += 20 + 8.0 * static_cast<double>(label.size()) + 24;
  }
  svg.text(width - right, ly + 18, "error bars: 95 % CI of the mean (Student t)", 11, "end",
           R"(fill="#555555")");
  return svg.finish();
}

void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc | std::ios::binary);
  if (!out) throw std::runtime_error("cannot open '" + path + "' for writing");
  out << text;
  out.flush();
  if (!out) throw std::runtime_error("writing '" + path + "' failed");
}

}  // namespace tacit::soccer
