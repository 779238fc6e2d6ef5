#include "tacit/soccer/sweep.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <stdexcept>

#include "tacit/soccer/svg.hpp"

namespace tacit::soccer {
namespace {

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

/// A finite number spanning the whole string, or nullopt.
std::optional<double> number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

std::vector<double> parse_loss_list(const std::string& text) {
  if (trim(text).empty()) throw std::invalid_argument("--loss: give at least one loss level");
  std::vector<double> out;
  std::set<double> seen;
  for (const std::string& raw : split(text, ',')) {
    const std::string item = trim(raw);
    if (item.empty()) throw std::invalid_argument("--loss: empty item in '" + text + "'");
    const std::optional<double> v = number(item);
    if (!v) throw std::invalid_argument("--loss: '" + item + "' is not a number");
    if (*v < 0.0 || *v > 100.0) {
      throw std::invalid_argument("--loss: " + item + " is outside 0..100 (percent)");
    }
    if (!seen.insert(*v).second) throw std::invalid_argument("--loss: " + item + " is repeated");
    out.push_back(*v);
  }
  return out;
}

BurstSpec parse_burst(const std::string& text) {
  BurstSpec b;
  bool have_r = false;
  std::set<std::string> keys;
  for (const std::string& raw : split(text, ',')) {
    const std::string item = trim(raw);
    const auto eq = item.find('=');
    if (eq == std::string::npos) {
      throw std::invalid_argument("--burst: '" + item + "' is not key=value (keys r, bad, good)");
    }
    const std::string key = trim(item.substr(0, eq));
    const std::string value = trim(item.substr(eq + 1));
    if (key != "r" && key != "bad" && key != "good") {
      throw std::invalid_argument("--burst: unknown key '" + key + "' (keys r, bad, good)");
    }
    if (!keys.insert(key).second) throw std::invalid_argument("--burst: " + key + " is repeated");
    const std::optional<double> v = number(value);
    if (!v || *v < 0.0 || *v > 1.0) {
      throw std::invalid_argument("--burst: " + key + " = '" + value +
                                  "' must be a probability in [0, 1]");
    }
    if (key == "r") {
      if (!(*v > 0.0)) throw std::invalid_argument("--burst: r must be > 0");
      b.r = *v;
      have_r = true;
    } else if (key == "bad") {
      b.loss_bad = *v;
    } else {
      b.loss_good = *v;
    }
  }
  if (!have_r) throw std::invalid_argument("--burst: r=... is required");
  if (!(b.loss_good < b.loss_bad)) {
    throw std::invalid_argument("--burst: good (P(loss | good)) must be < bad (P(loss | bad))");
  }
  return b;
}

LossParams loss_for_level(double percent, const std::optional<BurstSpec>& burst) {
  if (!std::isfinite(percent) || percent < 0.0 || percent > 100.0) {
    throw std::invalid_argument("loss level must be in 0..100 %");
  }
  const double level = percent / 100.0;
  LossParams l;
  l.side = LossSide::receiver;
  if (!burst) {
    l.model = level > 0.0 ? LossModel::bernoulli : LossModel::none;
    l.probability = level;
    return l;
  }
  const double g = burst->loss_good, b = burst->loss_bad;
  if (level < g || level > b) {
    throw std::invalid_argument("loss level " + svg_number(percent, 3) +
                                " % is not reachable with --burst good=" + svg_number(g, 4) +
                                ", bad=" + svg_number(b, 4) + " (needs good <= level <= bad)");
  }
  const double pi_bad = (level - g) / (b - g);
  const double p = pi_bad >= 1.0 ? 2.0 : pi_bad * burst->r / (1.0 - pi_bad);
  if (p > 1.0) {
    throw std::invalid_argument("loss level " + svg_number(percent, 3) +
                                " % needs P(good -> bad) > 1 with --burst r=" +
                                svg_number(burst->r, 4) + ": use a larger r");
  }
  l.model = LossModel::gilbert_elliott;
  l.gilbert_elliott.p = p;
  l.gilbert_elliott.r = burst->r;
  l.gilbert_elliott.one_minus_h = b;
  l.gilbert_elliott.one_minus_k = g;
  return l;
}

SweepCell summarize_cell(const std::string& mode, std::span<const MatchResult> results,
                         bool budgeted, int budget) {
  SweepCell c;
  c.summary = summarize(mode, results);  // throws on empty
  c.budgeted = budgeted;
  std::vector<double> agreement;
  double delivered = 0.0;
  for (const MatchResult& r : results) {
    if (budgeted && r.packets_sent > static_cast<std::uint64_t>(std::max(0, budget))) {
      throw std::logic_error("sweep: mode " + mode + " used " + std::to_string(r.packets_sent) +
                             " packets, over the budget of " + std::to_string(budget));
    }
    agreement.push_back(r.roles.agreement);
    delivered += static_cast<double>(r.packets_delivered);
  }
  c.agreement = mean_ci95(agreement);
  c.packets_delivered_mean = delivered / static_cast<double>(results.size());
  return c;
}

nlohmann::ordered_json sweep_json(const nlohmann::json& config, std::span<const SweepPoint> points,
                                  int budget) {
  using ojson = nlohmann::ordered_json;
  if (points.empty()) throw std::invalid_argument("sweep_json: no points");
  ojson doc;
  doc["config"] = ojson::parse(config.dump());
  ojson list = ojson::array();
  for (const SweepPoint& p : points) {
    if (p.cells.size() != points[0].cells.size()) {
      throw std::invalid_argument("sweep_json: points with different modes");
    }
    ojson point;
    point["loss_percent"] = p.loss_percent;
    ojson loss;
    if (p.loss.model == LossModel::gilbert_elliott) {
      loss["model"] = "gilbert_elliott";
      loss["p"] = p.loss.gilbert_elliott.p;
      loss["r"] = p.loss.gilbert_elliott.r;
      loss["one_minus_h"] = p.loss.gilbert_elliott.one_minus_h;
      loss["one_minus_k"] = p.loss.gilbert_elliott.one_minus_k;
    } else {
      loss["model"] = "bernoulli";
      loss["probability"] = p.loss.model == LossModel::bernoulli ? p.loss.probability : 0.0;
    }
    point["loss"] = loss;
    ojson modes = ojson::object();
    for (std::size_t m = 0; m < p.cells.size(); ++m) {
      const SweepCell& c = p.cells[m];
      if (c.summary.mode != points[0].cells[m].summary.mode) {
        throw std::invalid_argument("sweep_json: points with different modes");
      }
      ojson cell;
      cell["matches"] = c.summary.matches;
      ojson roles = ojson::object();
      for (Role r : report_roles()) {
        const MeanCi& o = c.summary.overlap[static_cast<std::size_t>(r)];
        roles[std::string(tacit::to_string(r))] = {{"overlap_s_per_min", o.mean}, {"ci95", o.ci95}};
      }
      cell["roles"] = roles;
      cell["overlap_total_s_per_min"] = {{"mean", c.summary.overlap_total.mean},
                                         {"ci95", c.summary.overlap_total.ci95}};
      cell["agreement"] = {{"mean", c.agreement.mean}, {"ci95", c.agreement.ci95}};
      cell["packets_per_team"] = {{"mean", c.summary.packets_mean}, {"max", c.summary.packets_max}};
      cell["budget"] = c.budgeted ? ojson(budget) : ojson(nullptr);
      cell["packets_delivered_per_match"] = c.packets_delivered_mean;
      cell["goals_for"] = c.summary.goals_for;
      cell["goals_against"] = c.summary.goals_against;
      modes[c.summary.mode] = cell;
    }
    point["modes"] = modes;
    list.push_back(point);
  }
  doc["points"] = list;
  return doc;
}

namespace {

/// One line panel at (x0, y0) of size w x h: x = loss %, y = value(point, mode).
template <typename Value>
void panel(SvgWriter& svg, std::span<const SweepPoint> points, double x0, double y0, double w,
           double h, const std::string& ylabel, double fixed_top, Value value) {
  const double left = 70, right = 15, top = 20, bottom = 50;
  const double px = x0 + left, py = y0 + top, pw = w - left - right, ph = h - top - bottom;
  double xmax = 0.0, ymax = fixed_top;
  for (const SweepPoint& p : points) {
    xmax = std::max(xmax, p.loss_percent);
    if (fixed_top <= 0.0) {
      for (std::size_t m = 0; m < p.cells.size(); ++m) {
        const MeanCi v = value(p, m);
        ymax = std::max(ymax, v.mean + v.ci95);
      }
    }
  }
  if (!(xmax > 0.0)) xmax = 1.0;
  if (!(ymax > 0.0)) ymax = 1.0;
  const double ystep = nice_tick_step(ymax, 5);
  const double ytop = fixed_top > 0.0 ? fixed_top : std::ceil(ymax / ystep - 1e-9) * ystep;
  const double xtop = xmax <= 100.0 ? 100.0 : xmax;
  auto X = [&](double v) { return px + pw * v / xtop; };
  auto Y = [&](double v) { return py + ph - ph * std::clamp(v / ytop, 0.0, 1.0); };
  for (double v = 0.0; v <= ytop + 1e-9; v += ystep) {
    svg.line(px, Y(v), px + pw, Y(v), R"(stroke="#dddddd" stroke-width="1")");
    svg.text(px - 8, Y(v) + 4, svg_number(v, 3), 12, "end");
  }
  for (double v = 0.0; v <= xtop + 1e-9; v += 20.0) {
    svg.line(X(v), py + ph, X(v), py + ph + 5, R"(stroke="black" stroke-width="1")");
    svg.text(X(v), py + ph + 20, svg_number(v, 0), 12, "middle");
  }
  svg.line(px, py, px, py + ph, R"(stroke="black" stroke-width="1.5")");
  svg.line(px, py + ph, px + pw, py + ph, R"(stroke="black" stroke-width="1.5")");
  svg.text(px + pw / 2, py + ph + 40, "loss on the team channel (%)", 13, "middle");
  const double lx = x0 + 18, ly = py + ph / 2;
  svg.text(lx, ly, ylabel, 13, "middle",
           "transform=\"rotate(-90 " + svg_number(lx) + " " + svg_number(ly) + ")\"");
  const std::size_t modes = points.front().cells.size();
  for (std::size_t m = 0; m < modes; ++m) {
    const std::string colour = kSeriesPalette[m % kSeriesPalette.size()];
    std::vector<SvgWriter::Point> line;
    for (const SweepPoint& p : points) {
      const MeanCi v = value(p, m);
      const double x = X(p.loss_percent);
      line.push_back({x, Y(v.mean)});
      if (v.ci95 > 0.0) {
        svg.line(x, Y(v.mean - v.ci95), x, Y(v.mean + v.ci95),
                 "stroke=\"" + colour + "\" stroke-width=\"1\" opacity=\"0.6\"");
      }
      svg.circle(x, Y(v.mean), 3, "fill=\"" + colour + "\"");
    }
    svg.polyline(line, "stroke=\"" + colour + "\" stroke-width=\"2\"");  // fill="none" is implied
  }
}

}  // namespace

std::string sweep_svg(std::span<const SweepPoint> points, const std::string& title) {
  if (points.empty() || points.front().cells.empty()) {
    throw std::invalid_argument("sweep_svg: no points");
  }
  std::vector<SweepPoint> sorted(points.begin(), points.end());
  std::stable_sort(sorted.begin(), sorted.end(), [](const SweepPoint& a, const SweepPoint& b) {
    return a.loss_percent < b.loss_percent;
  });
  const double width = 1100, height = 520, panel_w = 540, panel_h = 400;
  SvgWriter svg(width, height);
  svg.text(width / 2, 28, title, 17, "middle", R"(font-weight="bold")");
  const std::size_t striker = static_cast<std::size_t>(Role::striker);
  panel(svg, sorted, 10, 45, panel_w, panel_h, "striker overlap (s per minute of play)", 0.0,
        [&](const SweepPoint& p, std::size_t m) { return p.cells[m].summary.overlap[striker]; });
  panel(svg, sorted, 10 + panel_w, 45, panel_w, panel_h, "agreement (fraction of play)", 1.0,
        [](const SweepPoint& p, std::size_t m) { return p.cells[m].agreement; });
  double lx = 80;
  const double ly = height - 25;
  for (std::size_t m = 0; m < sorted.front().cells.size(); ++m) {
    const std::string colour = kSeriesPalette[m % kSeriesPalette.size()];
    svg.rect(lx, ly - 12, 14, 14, "fill=\"" + colour + "\"");
    const SweepCell& c = sorted.front().cells[m];
    const std::string label = c.summary.mode + " (K=" + std::to_string(c.summary.matches) + ")";
    svg.text(lx + 20, ly, label, 13, "start");
    lx += 20 + 8.0 * static_cast<double>(label.size()) + 24;
  }
  svg.text(width - 15, ly + 16, "bars: 95 % CI of the mean (Student t)", 11, "end",
           R"(fill="#555555")");
  return svg.finish();
}

namespace {

std::string decimals(double v, int n) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", n, v);
  return buf;
}

}  // namespace

std::string sweep_markdown(std::span<const SweepPoint> points, const std::string& title) {
  if (points.empty()) throw std::invalid_argument("sweep_markdown: no points");
  std::string md = "# " + title + "\n";
  const auto table = [&](const std::string& heading, auto cell) {
    md += "\n" + heading + "\n\n| loss % |";
    for (const SweepCell& c : points[0].cells) md += " " + c.summary.mode + " |";
    md += "\n|---:|";
    for (std::size_t m = 0; m < points[0].cells.size(); ++m) md += "---:|";
    md += "\n";
    for (const SweepPoint& p : points) {
      md += "| " + decimals(p.loss_percent, 0) + " |";
      for (const SweepCell& c : p.cells) md += " " + cell(c) + " |";
      md += "\n";
    }
  };
  const auto striker = static_cast<std::size_t>(Role::striker);
  table("Striker overlap (s per minute of play, mean ± 95 % CI):", [&](const SweepCell& c) {
    const MeanCi& m = c.summary.overlap[striker];
    return decimals(m.mean, 3) + " ± " + decimals(m.ci95, 3);
  });
  table("Total overlap (s per minute of play):", [](const SweepCell& c) {
    return decimals(c.summary.overlap_total.mean, 2) + " ± " +
           decimals(c.summary.overlap_total.ci95, 2);
  });
  table("Agreement (fraction of playing time):", [](const SweepCell& c) {
    return decimals(c.agreement.mean, 3) + " ± " + decimals(c.agreement.ci95, 3);
  });
  table("Packets per team, mean / max (and delivered per match):", [](const SweepCell& c) {
    return decimals(c.summary.packets_mean, 0) + " / " + std::to_string(c.summary.packets_max) +
           " (" + decimals(c.packets_delivered_mean, 0) + ")";
  });
  table("Goals against per match:",
        [](const SweepCell& c) { return decimals(c.summary.goals_against, 2); });
  return md;
}

}  // namespace tacit::soccer
