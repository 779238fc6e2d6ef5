#include "tacit/soccer/snapshot_svg.hpp"

#include <algorithm>
#include <cmath>

#include "tacit/soccer/svg.hpp"

namespace tacit::soccer {
namespace {

constexpr double kScale = 80.0;  // px per metre
constexpr double kPi = 3.141592653589793;

struct Mapper {
  double ox, oy;  // SVG position of the field origin
  SvgWriter::Point operator()(Vec2 p) const {
    if (!is_finite(p)) p = {};
    return {ox + p.x * kScale, oy - p.y * kScale};
  }
};

void field_lines(SvgWriter& svg, const FieldDimensions& f, const Mapper& m) {
  const char* line = R"(stroke="white" stroke-width="4" fill="none")";
  const double hl = f.half_length(), hw = f.half_width();
  auto box = [&](double x0, double y0, double x1, double y1) {
    const auto a = m({x0, y1}), b = m({x1, y0});
    svg.rect(std::min(a.x, b.x), std::min(a.y, b.y), std::abs(b.x - a.x), std::abs(b.y - a.y),
             line);
  };
  box(-hl, -hw, hl, hw);
  const auto t = m({0, hw}), b = m({0, -hw});
  svg.line(t.x, t.y, b.x, b.y, line);
  const auto c = m({0, 0});
  svg.circle(c.x, c.y, f.centre_circle_radius * kScale, line);
  svg.circle(c.x, c.y, 4, R"(fill="white")");
  for (double s : {-1.0, 1.0}) {
    box(s > 0 ? hl - f.penalty_area_length : -hl, -f.penalty_area_width / 2,
        s > 0 ? hl : -hl + f.penalty_area_length, f.penalty_area_width / 2);
    box(s > 0 ? hl - f.goal_area_length : -hl, -f.goal_area_width / 2,
        s > 0 ? hl : -hl + f.goal_area_length, f.goal_area_width / 2);
    const auto pm = m({s * (hl - f.penalty_mark_distance), 0});
    svg.circle(pm.x, pm.y, 4, R"(fill="white")");
    // Goal: posts and the net behind the line.
    const double depth = 0.5;
    const auto g0 = m({s * hl, f.goal_width / 2}), g1 = m({s * (hl + depth), -f.goal_width / 2});
    svg.rect(std::min(g0.x, g1.x), std::min(g0.y, g1.y), std::abs(g1.x - g0.x),
             std::abs(g1.y - g0.y),
             s > 0 ? R"(fill="#f4f4f4" fill-opacity="0.5" stroke="#555" stroke-width="2")"
                   : R"(fill="#f4f4f4" fill-opacity="0.5" stroke="#555" stroke-width="2")");
    for (double py : {-f.goal_width / 2, f.goal_width / 2}) {
      const auto p = m({s * hl, py});
      svg.circle(p.x, p.y, 0.05 * kScale, R"(fill="white" stroke="#333" stroke-width="1.5")");
    }
  }
}

/// The opponents' areas of interest (wedges) and their ellipses.
void opponent_areas(SvgWriter& svg, const SnapshotScene& scene, const Mapper& m) {
  svg.begin_group(R"(id="opponent-areas")");
  for (const SnapshotOpponent& o : scene.opponents) {
    const Vec2 f1 = is_finite(o.focus1) ? o.focus1 : Vec2{};
    const Vec2 f2 = is_finite(o.focus2) ? o.focus2 : f1;
    const double c = distance(f1, f2) / 2.0;
    const double a = c + scene.ellipse_margin;
    const double b = std::sqrt(std::max(0.0, a * a - c * c));
    const auto centre = m((f1 + f2) * 0.5);
    const double angle_deg = c > 1e-9 ? -(f2 - f1).angle() * 180.0 / kPi : 0.0;
    const double opacity = std::clamp(o.confidence, 0.2, 1.0);
    svg.ellipse(centre.x, centre.y, a * kScale, b * kScale, angle_deg,
                "fill=\"#3050ff\" fill-opacity=\"" + svg_number(0.12 * opacity) +
                    "\" stroke=\"#2040d0\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"");
    // Wedge of the area of interest: half-angle 25 deg, length max(|F1F2|, 0.6 m).
    const double len = std::max(2.0 * c, 0.6);
    const double hd = std::isfinite(o.heading) ? o.heading : 0.0;
    svg.polygon({m(f1), m(f1 + Vec2::from_polar(len, hd + 0.436)),
                 m(f1 + Vec2::from_polar(len, hd - 0.436))},
                R"(fill="#ffd23c" fill-opacity="0.35" stroke="#c89600" stroke-width="1")");
  }
  svg.end_group();
}

/// The legend from height `y` down (wraps to a second row).
void legend(SvgWriter& svg, double w, double y) {
  double ly = y;
  double lx = 20;
  auto entry = [&](const std::string& label, const std::string& shape_style, bool dot) {
    const double wdt = 24 + 7.5 * static_cast<double>(label.size()) + 18;
    if (lx + wdt > w - 10) {
      lx = 20;
      ly += 24;
    }
    if (dot) {
      svg.circle(lx + 6, ly - 4, 6, shape_style);
    } else {
      svg.line(lx, ly - 4, lx + 18, ly - 4, shape_style);
    }
    svg.text(lx + 24, ly, label, 13, "start");
    lx += wdt;
  };
  entry("teammate", R"(fill="#f0f0f0" stroke="black")", true);
  entry("self", R"(fill="#ff5050" stroke="black")", true);
  entry("opponent F_i", R"(fill="#1f3fbf")", true);
  entry("F_i+1", R"(fill="#00d0e0")", true);
  entry("ball", R"(fill="#ff8c00" stroke="black")", true);
  entry("node", R"(fill="#e01010")", true);
  entry("edge", R"(stroke="#e01010" stroke-width="2.5")", false);
  entry("Delaunay", R"(stroke="black")", false);
  entry("target", R"(fill="#ffef00" stroke="#c8b000")", true);
  entry("truth", R"(fill="none" stroke="#bbbbbb" stroke-width="2")", true);
}

}  // namespace

std::string snapshot_svg(const SnapshotScene& scene) {
  const FieldDimensions& f = scene.field;
  const double margin = f.border + 0.3;
  const double title_h = 40.0, legend_h = 64.0;
  const double w = (f.length + 2 * margin) * kScale;
  const double h = (f.width + 2 * margin) * kScale + title_h + legend_h;
  SvgWriter svg(w, h);
  const Mapper m{w / 2.0, title_h + (f.width / 2 + margin) * kScale};

  svg.text(w / 2, 27, scene.title, 20, "middle", R"(font-weight="bold")");
  {
    const auto a = m({-f.half_length() - f.border, f.half_width() + f.border});
    svg.rect(a.x, a.y, (f.length + 2 * f.border) * kScale, (f.width + 2 * f.border) * kScale,
             R"(fill="#3c8d3c")");
  }
  field_lines(svg, f, m);

  opponent_areas(svg, scene, m);  // areas of interest and ellipses under everything else

  svg.begin_group(R"(id="delaunay")");
  for (const auto& e : scene.delaunay_edges) {
    std::vector<SvgWriter::Point> pts;
    for (Vec2 p : e) pts.push_back(m(p));
    svg.polyline(pts, R"(stroke="black" stroke-width="1" stroke-opacity="0.7")");
  }
  svg.end_group();
  svg.begin_group(R"(id="voronoi")");
  for (const auto& e : scene.edges) {
    std::vector<SvgWriter::Point> pts;
    for (Vec2 p : e) pts.push_back(m(p));
    svg.polyline(pts, R"(stroke="#e01010" stroke-width="2.5")");
  }
  for (Vec2 nd : scene.nodes) {
    const auto p = m(nd);
    svg.circle(p.x, p.y, 5, R"(fill="#e01010" stroke="white" stroke-width="1")");
  }
  svg.end_group();

  svg.begin_group(R"(id="truth")");
  for (const Pose2& r : scene.true_robots) {
    const auto p = m(r.position);
    svg.circle(p.x, p.y, 0.15 * kScale, R"(fill="none" stroke="#bbbbbb" stroke-width="2")");
  }
  if (scene.true_ball) {
    const auto p = m(*scene.true_ball);
    svg.circle(p.x, p.y, 0.08 * kScale, R"(fill="none" stroke="#bbbbbb" stroke-width="2")");
  }
  svg.end_group();

  svg.begin_group(R"(id="opponents")");
  for (const SnapshotOpponent& o : scene.opponents) {
    const Vec2 f1 = is_finite(o.focus1) ? o.focus1 : Vec2{};
    const Vec2 f2 = is_finite(o.focus2) ? o.focus2 : f1;
    const auto p = m(is_finite(o.position) ? o.position : f1);
    svg.circle(p.x, p.y, 0.15 * kScale, R"(fill="#1f3fbf" fill-opacity="0.25" stroke="#1f3fbf")");
    const auto a = m(f1), b = m(f2);
    svg.line(a.x, a.y, b.x, b.y, R"(stroke="#1f3fbf" stroke-width="1.5")");
    svg.circle(a.x, a.y, 5, R"(fill="#1f3fbf")");
    svg.circle(b.x, b.y, 5, R"(fill="#00d0e0" stroke="#007080" stroke-width="1")");
  }
  svg.end_group();

  svg.begin_group(R"(id="targets")");
  for (const SnapshotTarget& t : scene.targets) {
    const auto p = m(t.position);
    const double s = 6;
    svg.line(p.x - s, p.y - s, p.x + s, p.y + s, R"(stroke="#ffef00" stroke-width="3")");
    svg.line(p.x - s, p.y + s, p.x + s, p.y - s, R"(stroke="#ffef00" stroke-width="3")");
    svg.text(p.x + 8, p.y + 14, t.label, 11, "start",
             R"(fill="#ffef00" stroke="#204020" stroke-width="2.5" paint-order="stroke")");
  }
  svg.end_group();

  svg.begin_group(R"(id="teammates")");
  for (const SnapshotRobot& r : scene.teammates) {
    const auto p = m(r.pose.position);
    const std::string fill = r.self ? "#ff5050" : "#f0f0f0";
    svg.circle(p.x, p.y, 0.15 * kScale,
               "fill=\"" + fill + "\" fill-opacity=\"" + (r.active ? "1" : "0.4") +
                   "\" stroke=\"black\" stroke-width=\"2\"");
    const double hd = std::isfinite(r.pose.heading) ? r.pose.heading : 0.0;
    const auto tip = m(r.pose.position + Vec2::from_polar(0.3, hd));
    svg.line(p.x, p.y, tip.x, tip.y, R"(stroke="black" stroke-width="3")");
    svg.text(p.x, p.y + 5, std::to_string(r.number), 13, "middle", R"(font-weight="bold")");
    svg.text(p.x, p.y - 0.15 * kScale - 6, r.label, 13, "middle",
             R"(fill="black" stroke="white" stroke-width="3" paint-order="stroke")");
  }
  svg.end_group();

  if (scene.ball_valid) {
    const auto p = m(scene.ball);
    svg.circle(p.x, p.y, 0.07 * kScale, R"(fill="#ff8c00" stroke="black" stroke-width="1.5")");
  }

  legend(svg, w, h - legend_h + 24);
  return svg.finish();
}

}  // namespace tacit::soccer
