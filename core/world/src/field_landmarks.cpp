#include "tacit/core/field_landmarks.hpp"

#include "param_check.hpp"

namespace tacit {

void validate_field(const FieldDimensions& f) {
  using namespace detail;
  const char* o = "FieldDimensions";
  require_positive(f.length, o, "length");
  require_positive(f.width, o, "width");
  require_non_negative(f.border, o, "border");
  require_positive(f.goal_width, o, "goal_width");
  require_positive(f.goal_area_length, o, "goal_area_length");
  require_positive(f.goal_area_width, o, "goal_area_width");
  require_positive(f.penalty_area_length, o, "penalty_area_length");
  require_positive(f.penalty_area_width, o, "penalty_area_width");
  require_positive(f.penalty_mark_distance, o, "penalty_mark_distance");
  require_positive(f.centre_circle_radius, o, "centre_circle_radius");
  require(f.goal_width < f.goal_area_width, o, "goal_width", "must be < goal_area_width");
  require(f.goal_area_width < f.penalty_area_width, o, "goal_area_width",
          "must be < penalty_area_width");
  require(f.penalty_area_width < f.width, o, "penalty_area_width", "must be < width");
  require(f.goal_area_length < f.penalty_area_length, o, "goal_area_length",
          "must be < penalty_area_length");
  require(f.penalty_area_length < f.half_length(), o, "penalty_area_length",
          "must be < length / 2");
  require(f.penalty_mark_distance < f.half_length(), o, "penalty_mark_distance",
          "must be < length / 2");
  require(f.centre_circle_radius < f.half_width() && f.centre_circle_radius < f.half_length(), o,
          "centre_circle_radius", "must fit inside the field");
}

std::vector<Landmark> field_landmarks(const FieldDimensions& f) {
  validate_field(f);
  const double hl = f.half_length();
  const double hw = f.half_width();
  std::vector<Landmark> out;
  auto add = [&](LandmarkKind kind, double x, double y) {
    out.push_back({static_cast<int>(out.size()), kind, {x, y}});
  };
  add(LandmarkKind::centre_spot, 0.0, 0.0);
  for (double x : {-hl, hl}) {
    add(LandmarkKind::goal_post, x, f.goal_width / 2.0);
    add(LandmarkKind::goal_post, x, -f.goal_width / 2.0);
  }
  for (double x : {-hl, hl}) {
    add(LandmarkKind::corner, x, hw);
    add(LandmarkKind::corner, x, -hw);
  }
  add(LandmarkKind::penalty_mark, -hl + f.penalty_mark_distance, 0.0);
  add(LandmarkKind::penalty_mark, hl - f.penalty_mark_distance, 0.0);
  add(LandmarkKind::t_junction, 0.0, hw);
  add(LandmarkKind::t_junction, 0.0, -hw);
  for (double x : {-hl, hl}) {
    add(LandmarkKind::t_junction, x, f.goal_area_width / 2.0);
    add(LandmarkKind::t_junction, x, -f.goal_area_width / 2.0);
  }
  for (double x : {-hl, hl}) {
    add(LandmarkKind::t_junction, x, f.penalty_area_width / 2.0);
    add(LandmarkKind::t_junction, x, -f.penalty_area_width / 2.0);
  }
  for (double sx : {-1.0, 1.0}) {
    const double x = sx * (hl - f.goal_area_length);
    add(LandmarkKind::l_junction, x, f.goal_area_width / 2.0);
    add(LandmarkKind::l_junction, x, -f.goal_area_width / 2.0);
  }
  for (double sx : {-1.0, 1.0}) {
    const double x = sx * (hl - f.penalty_area_length);
    add(LandmarkKind::l_junction, x, f.penalty_area_width / 2.0);
    add(LandmarkKind::l_junction, x, -f.penalty_area_width / 2.0);
  }
  add(LandmarkKind::x_junction, 0.0, f.centre_circle_radius);
  add(LandmarkKind::x_junction, 0.0, -f.centre_circle_radius);
  return out;
}

const Landmark* find_landmark(std::span<const Landmark> landmarks, int id) {
  if (id >= 0 && static_cast<std::size_t>(id) < landmarks.size() &&
      landmarks[static_cast<std::size_t>(id)].id == id) {
    return &landmarks[static_cast<std::size_t>(id)];
  }
  for (const Landmark& l : landmarks) {
    if (l.id == id) return &l;
  }
  return nullptr;
}

}  // namespace tacit
