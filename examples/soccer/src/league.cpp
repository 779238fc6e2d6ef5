#include "tacit/soccer/league.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "tacit/soccer/svg.hpp"

namespace tacit::soccer {
namespace {

std::string league_fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string signed_fmt(double v, int decimals) {
  const std::string s = league_fixed(v, decimals);
  return v > 0.0 && s != league_fixed(0.0, decimals) ? "+" + s : s;
}

/// Mean goal difference per match of `row` against `col` (row's goals - col's), if they met.
std::optional<MeanCi> cell(std::span<const LeaguePair> pairs, const std::string& row,
                           const std::string& col) {
  for (const LeaguePair& p : pairs) {
    if (p.a == row && p.b == col) return p.summary.goal_difference;
    if (p.b == row && p.a == col) {
      return MeanCi{-p.summary.goal_difference.mean, p.summary.goal_difference.ci95};
    }
  }
  return std::nullopt;
}

}  // namespace

std::vector<LeagueRow> league_table(std::span<const std::string> modes,
                                    std::span<const LeaguePair> pairs) {
  std::vector<LeagueRow> rows;
  std::vector<std::vector<double>> gd(modes.size());
  for (const std::string& m : modes) {
    LeagueRow row;
    row.mode = m;
    rows.push_back(row);
  }
  auto index = [&](const std::string& m) {
    const auto it = std::find(modes.begin(), modes.end(), m);
    if (it == modes.end()) throw std::invalid_argument("league_table: unknown mode " + m);
    return static_cast<std::size_t>(it - modes.begin());
  };
  for (const LeaguePair& p : pairs) {
    const std::size_t ia = index(p.a), ib = index(p.b);
    for (const DuelResult& r : p.results) {
      const std::size_t sa = slot_of(r, p.a, p.b);
      const int ga = r.teams[sa].goals, gb = r.teams[1 - sa].goals;
      for (const auto& [i, f, a] : {std::tuple{ia, ga, gb}, std::tuple{ib, gb, ga}}) {
        LeagueRow& row = rows[i];
        ++row.played;
        row.goals_for += f;
        row.goals_against += a;
        if (f > a) {
          ++row.won;
          row.points += 3;
        } else if (f == a) {
          ++row.drawn;
          row.points += 1;
        } else {
          ++row.lost;
        }
        gd[i].push_back(static_cast<double>(f - a));
      }
    }
  }
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i].goal_difference = mean_ci95(gd[i]);
  std::stable_sort(rows.begin(), rows.end(), [](const LeagueRow& x, const LeagueRow& y) {
    if (x.points != y.points) return x.points > y.points;
    const int dx = x.goals_for - x.goals_against, dy = y.goals_for - y.goals_against;
    if (dx != dy) return dx > dy;
    return x.goals_for > y.goals_for;
  });
  return rows;
}

nlohmann::ordered_json league_json(const nlohmann::json& config, std::span<const LeagueRow> table,
                                   std::span<const LeaguePair> pairs, int budget) {
  using ojson = nlohmann::ordered_json;
  ojson doc;
  doc["config"] = ojson::parse(config.dump());
  ojson rows = ojson::array();
  for (const LeagueRow& r : table) {
    ojson j;
    j["mode"] = r.mode;
    j["played"] = r.played;
    j["won"] = r.won;
    j["drawn"] = r.drawn;
    j["lost"] = r.lost;
    j["goals_for"] = r.goals_for;
    j["goals_against"] = r.goals_against;
    j["goal_difference"] = {{"total", r.goals_for - r.goals_against},
                            {"mean", r.goal_difference.mean},
                            {"ci95", r.goal_difference.ci95}};
    j["points"] = r.points;
    rows.push_back(j);
  }
  doc["table"] = rows;
  ojson list = ojson::array();
  for (const LeaguePair& p : pairs) {
    ojson j;
    j["a"] = p.a;
    j["b"] = p.b;
    j["summary"] = duel_summary_json(p.summary);
    ojson matches = ojson::array();
    for (const DuelResult& r : p.results) matches.push_back(duel_match_json(r, budget));
    j["matches"] = matches;
    list.push_back(j);
  }
  doc["pairs"] = list;
  return doc;
}

std::string league_markdown(std::span<const std::string> modes, std::span<const LeagueRow> table,
                            std::span<const LeaguePair> pairs, const std::string& title) {
  std::string md = "# " + title + "\n\n";
  md +=
      "| # | mode | played | won | drawn | lost | goals | goal difference per match (95 % CI) "
      "| points |\n|---:|---|---:|---:|---:|---:|---:|---:|---:|\n";
  int place = 0;
  for (const LeagueRow& r : table) {
    md += "| " + std::to_string(++place) + " | " + r.mode + " | " + std::to_string(r.played) +
          " | " + std::to_string(r.won) + " | " + std::to_string(r.drawn) + " | " +
          std::to_string(r.lost) + " | " + std::to_string(r.goals_for) + ":" +
          std::to_string(r.goals_against) + " | " + signed_fmt(r.goal_difference.mean, 2) + " ± " +
          league_fixed(r.goal_difference.ci95, 2) + " | " + std::to_string(r.points) + " |\n";
  }
  md += "\nGoal difference per match, row against column (mean ± 95 % CI):\n\n|  |";
  for (const std::string& m : modes) md += " " + m + " |";
  md += "\n|---|";
  for (std::size_t i = 0; i < modes.size(); ++i) md += "---:|";
  md += "\n";
  for (const std::string& row : modes) {
    md += "| " + row + " |";
    for (const std::string& col : modes) {
      const std::optional<MeanCi> c = row == col ? std::nullopt : cell(pairs, row, col);
      md += c ? " " + signed_fmt(c->mean, 2) + " ± " + league_fixed(c->ci95, 2) + " |" : " — |";
    }
    md += "\n";
  }
  return md;
}

std::string league_svg(std::span<const std::string> modes, std::span<const LeaguePair> pairs,
                       const std::string& title) {
  if (modes.size() < 2) throw std::invalid_argument("league_svg: need two modes or more");
  const double cw = 120, ch = 56, left = 130, top = 90;
  const double n = static_cast<double>(modes.size());
  const double width = left + cw * n + 30, height = top + ch * n + 70;
  SvgWriter svg(width, height);
  svg.text(width / 2, 28, title, 17, "middle", R"(font-weight="bold")");
  svg.text(width / 2, 50, "goal difference per match, row mode minus column mode (mean ± 95 % CI)",
           12, "middle", R"(fill="#555555")");
  double scale = 0.5;  // the colour saturates at |mean| = scale (at least half a goal)
  for (const LeaguePair& p : pairs)
    scale = std::max(scale, std::abs(p.summary.goal_difference.mean));
  for (std::size_t c = 0; c < modes.size(); ++c) {
    svg.text(left + cw * (static_cast<double>(c) + 0.5), top - 10, modes[c], 13, "middle");
  }
  for (std::size_t r = 0; r < modes.size(); ++r) {
    const double y = top + ch * static_cast<double>(r);
    svg.text(left - 10, y + ch / 2 + 5, modes[r], 13, "end");
    for (std::size_t c = 0; c < modes.size(); ++c) {
      const double x = left + cw * static_cast<double>(c);
      const std::optional<MeanCi> v = r == c ? std::nullopt : cell(pairs, modes[r], modes[c]);
      if (!v) {
        svg.rect(x, y, cw, ch, R"(fill="#eeeeee" stroke="#ffffff" stroke-width="2")");
        continue;
      }
      const double t = std::clamp(v->mean / scale, -1.0, 1.0);
      // White to blue (row wins) or to red (row loses).
      const int k = static_cast<int>(std::lround(255.0 * (1.0 - std::abs(t) * 0.75)));
      char colour[16];
      if (t >= 0.0) {
        std::snprintf(colour, sizeof colour, "#%02x%02xff", k, k);
      } else {
        std::snprintf(colour, sizeof colour, "#ff%02x%02x", k, k);
      }
      const bool significant = std::abs(v->mean) > v->ci95 && v->ci95 > 0.0;
      svg.rect(x, y, cw, ch,
               std::string("fill=\"") + colour + "\" stroke=\"" +
                   (significant ? "#000000\" stroke-width=\"3\"" : "#ffffff\" stroke-width=\"2\""));
      svg.text(x + cw / 2, y + ch / 2 - 2, signed_fmt(v->mean, 2), 15, "middle");
      svg.text(x + cw / 2, y + ch / 2 + 16, "± " + league_fixed(v->ci95, 2), 11, "middle");
    }
  }
  svg.text(left, height - 25,
           "thick border: the 95 % CI excludes 0; blue: the row mode scores more", 11, "start",
           R"(fill="#555555")");
  return svg.finish();
}

}  // namespace tacit::soccer
