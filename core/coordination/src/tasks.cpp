#include "tacit/core/tasks.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace tacit {
namespace {

struct Frame {
  Vec2 b, G, T, u, k;
  double s = 1.0, h = 0.0, ds = 1.0, fs = 1.0;
  bool defend = false;
};

Frame make_frame(Vec2 ball, Context context, const FieldDimensions& f, const TaskParams& p) {
  if (!is_finite(ball)) throw std::invalid_argument("role targets: ball position is not finite");
  Frame fr;
  fr.b = clamp_to_field(ball, f, 0.0);
  fr.G = f.own_goal();
  fr.T = f.opponent_goal();
  fr.h = f.half_length();
  fr.u = (fr.b - fr.G).normalized();
  if (fr.u == Vec2{}) fr.u = {1.0, 0.0};
  fr.k = (fr.T - fr.b).normalized();
  if (fr.k == Vec2{}) fr.k = {1.0, 0.0};
  fr.s = fr.b.y >= 0.0 ? 1.0 : -1.0;
  if (context == Context::defend) {
    fr.defend = true;
    fr.ds = p.defend_depth_scale;
    fr.fs = p.defend_forward_scale;
  }
  return fr;
}

Vec2 goalie(const Frame& fr, const FieldDimensions& f, const TaskParams& p) {
  Vec2 g = fr.G + fr.u * p.goalie_radius;
  g.x = std::clamp(g.x, -fr.h + 0.1, -fr.h + std::max(0.1, f.goal_area_length));
  g.y = std::clamp(g.y, -f.goal_width / 2.0, f.goal_width / 2.0);
  return g;
}

Vec2 striker(const Frame& fr, const TaskParams& p) {
  return fr.b - fr.k * p.striker_behind;
}

/// d1: defender1's distance from the own goal centre along u.
double defender1_depth(const Frame& fr, const TaskParams& p) {
  const double far = p.defender1_depth * fr.ds;
  return std::clamp(distance(fr.b, fr.G) - p.defender_ball_gap, std::min(p.defender_min_depth, far),
                    far);
}

Vec2 defender1(const Frame& fr, const TaskParams& p) {
  return fr.G + fr.u * defender1_depth(fr, p);
}

Vec2 defender2(const Frame& fr, const TaskParams& p, double side) {
  return fr.G + fr.u * (p.defender2_depth * fr.ds) + Vec2{0.0, side * p.defender2_lateral};
}

Vec2 jolly(const Frame& fr, const TaskParams& p) {
  if (fr.defend && p.defend_jolly_gap > 0.0) {
    const double d1 = defender1_depth(fr, p);
    const double near_ball = distance(fr.b, fr.G) - 0.5 * p.defender_ball_gap;
    return fr.G + fr.u * std::min(d1 + p.defend_jolly_gap, std::max(d1, near_ball));
  }
  return {fr.b.x + p.jolly_ahead * fr.fs, -fr.s * p.jolly_y};
}

Vec2 jolly_centre(const Frame& fr, const TaskParams& p) {
  return {fr.b.x + (p.jolly_ahead + 0.5) * fr.fs, 0.0};
}

double libero_x(const Frame& fr, const FieldDimensions& f, const TaskParams& p) {
  return -fr.h + f.penalty_area_length + p.libero_gap;
}

Vec2 libero(const Frame& fr, const FieldDimensions& f, const TaskParams& p) {
  return {libero_x(fr, f, p), std::clamp(0.25 * fr.b.y, -f.goal_width / 2.0, f.goal_width / 2.0)};
}

Vec2 libero_ball_side(const Frame& fr, const FieldDimensions& f, const TaskParams& p) {
  return {libero_x(fr, f, p), fr.s * std::max(0.0, f.penalty_area_width / 2.0 - 0.5)};
}

Vec2 supporter(const Frame& fr, const TaskParams& p) {
  return striker(fr, p) - fr.k * p.supporter_behind + Vec2{0.0, -fr.s * p.supporter_lateral};
}

Vec2 second_forward(const Frame& fr, const TaskParams& p) {
  return {fr.b.x + p.second_forward_ahead * fr.fs, fr.s * p.second_forward_y};
}

struct Variant {
  const char* name;
  Vec2 target;
};

/// A role's variants (one or two), without a heap allocation.
struct Variants {
  std::array<Variant, 2> v;
  std::size_t count;
  explicit Variants(Variant a) : v{a, a}, count(1) {}
  Variants(Variant a, Variant b) : v{a, b}, count(2) {}
  const Variant& front() const { return v[0]; }
};

Variants variants(Role role, const Frame& fr, const FieldDimensions& f, const TaskParams& p) {
  switch (role) {
    case Role::goalie:
      return Variants({"goalie", goalie(fr, f, p)});
    case Role::striker:
      return Variants({"striker", striker(fr, p)});
    case Role::defender1:
      return Variants({"defender1", defender1(fr, p)});
    case Role::jolly:
      return Variants({"jolly", jolly(fr, p)}, {"jolly_centre", jolly_centre(fr, p)});
    case Role::defender2:
      return Variants({"defender2", defender2(fr, p, -fr.s)},
                      {"defender2_ball_side", defender2(fr, p, fr.s)});
    case Role::libero:
      return Variants({"libero", libero(fr, f, p)},
                      {"libero_ball_side", libero_ball_side(fr, f, p)});
    case Role::supporter:
      return Variants({"supporter", supporter(fr, p)}, {"second_forward", second_forward(fr, p)});
  }
  throw std::invalid_argument("role targets: invalid role value");
}

}  // namespace

Vec2 clamp_to_field(Vec2 p, const FieldDimensions& f, double margin) {
  const double hx = std::max(0.0, f.half_length() - margin);
  const double hy = std::max(0.0, f.half_width() - margin);
  return {std::clamp(p.x, -hx, hx), std::clamp(p.y, -hy, hy)};
}

void validate(const TaskParams& p, const FieldDimensions& f) {
  const double values[] = {p.field_margin,         p.goalie_radius,
                           p.striker_behind,       p.defender1_depth,
                           p.defender2_depth,      p.defender_min_depth,
                           p.defender_ball_gap,    p.defender2_lateral,
                           p.jolly_ahead,          p.jolly_y,
                           p.libero_gap,           p.supporter_behind,
                           p.supporter_lateral,    p.second_forward_ahead,
                           p.second_forward_y,     p.defend_depth_scale,
                           p.defend_forward_scale, p.defend_jolly_gap};
  for (double v : values) {
    if (!std::isfinite(v) || v < 0.0) {
      throw std::invalid_argument("TaskParams: every value must be finite and >= 0");
    }
  }
  if (!(f.length > 0.0) || !(f.width > 0.0) || !std::isfinite(f.length) ||
      !std::isfinite(f.width)) {
    throw std::invalid_argument("FieldDimensions: length and width must be finite and > 0");
  }
  if (2.0 * p.field_margin >= f.length || 2.0 * p.field_margin >= f.width) {
    throw std::invalid_argument("TaskParams: field_margin leaves no field");
  }
}

Vec2 role_target(Role role, Vec2 ball, Context context, const FieldDimensions& field,
                 const TaskParams& params) {
  const Frame fr = make_frame(ball, context, field, params);
  return clamp_to_field(variants(role, fr, field, params).front().target, field,
                        params.field_margin);
}

std::vector<Task> make_tasks(const DistributedWorldModel& dwm, Context context,
                             const ContextProfile& profile, const FieldDimensions& field,
                             const TaskParams& params) {
  const Frame fr = make_frame(dwm.ball.position, context, field, params);
  std::vector<Task> tasks;
  tasks.reserve(2 * (1 + profile.field_priority.size()));  // at most two variants per role
  auto add = [&](Role role) {
    const Variants vs = variants(role, fr, field, params);
    for (std::size_t v = 0; v < vs.count; ++v) {
      Task t;
      t.name = vs.v[v].name;
      t.role = role;
      t.rank = static_cast<int>(tasks.size());
      t.variant = static_cast<int>(v);
      t.target = clamp_to_field(vs.v[v].target, field, params.field_margin);
      tasks.push_back(std::move(t));
    }
  };
  add(Role::goalie);
  for (Role r : profile.field_priority) add(r);
  return tasks;
}

}  // namespace tacit
