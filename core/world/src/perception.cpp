#include "tacit/core/perception.hpp"

#include "param_check.hpp"

namespace tacit {

void PerceptionLimits::validate() const {
  using namespace detail;
  const char* o = "PerceptionLimits";
  require_positive(max_observation_range, o, "max_observation_range");
  require_non_negative(max_off_field, o, "max_off_field");
  require_positive(max_odometry_translation, o, "max_odometry_translation");
  require_positive(max_odometry_rotation, o, "max_odometry_rotation");
}

void PerceptionRejects::count(PerceptionItem item) {
  switch (item) {
    case PerceptionItem::frame:
      ++frames;
      break;
    case PerceptionItem::odometry:
      ++odometry;
      break;
    case PerceptionItem::ball:
      ++balls;
      break;
    case PerceptionItem::obstacle:
      ++obstacles;
      break;
    case PerceptionItem::landmark:
      ++landmarks;
      break;
    case PerceptionItem::external_pose:
      ++external_poses;
      break;
  }
}

const char* to_string(PerceptionItem item) {
  switch (item) {
    case PerceptionItem::frame:
      return "frame";
    case PerceptionItem::odometry:
      return "odometry";
    case PerceptionItem::ball:
      return "ball";
    case PerceptionItem::obstacle:
      return "obstacle";
    case PerceptionItem::landmark:
      return "landmark";
    case PerceptionItem::external_pose:
      return "external_pose";
  }
  return "?";
}

const char* to_string(RejectReason reason) {
  switch (reason) {
    case RejectReason::non_finite:
      return "non_finite";
    case RejectReason::time_went_backwards:
      return "time_went_backwards";
    case RejectReason::out_of_range:
      return "out_of_range";
    case RejectReason::off_field:
      return "off_field";
    case RejectReason::unknown_landmark:
      return "unknown_landmark";
    case RejectReason::bad_confidence:
      return "bad_confidence";
  }
  return "?";
}

}  // namespace tacit
