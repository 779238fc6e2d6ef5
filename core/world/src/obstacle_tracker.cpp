#include "tacit/core/obstacle_tracker.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <tuple>

#include "angles.hpp"
#include "param_check.hpp"
#include "symmetrize.hpp"
#include "tacit/core/small_stable_sort.hpp"

namespace tacit {

void ObstacleTrackerParams::validate() const {
  using namespace detail;
  const char* o = "ObstacleTrackerParams";
  require_positive(gate_mahalanobis2, o, "gate_mahalanobis2");
  require_positive(max_association_distance, o, "max_association_distance");
  require_non_negative(duplicate_distance, o, "duplicate_distance");
  require_positive(measurement_stddev_base, o, "measurement_stddev_base");
  require_non_negative(measurement_stddev_per_metre, o, "measurement_stddev_per_metre");
  require_non_negative(acceleration_noise, o, "acceleration_noise");
  require_positive(initial_velocity_stddev, o, "initial_velocity_stddev");
  require_positive(max_speed, o, "max_speed");
  require_non_negative(moving_speed_threshold, o, "moving_speed_threshold");
  require_non_negative(moving_significance, o, "moving_significance");
  require(std::isfinite(default_heading), o, "default_heading", "must be finite");
  require_unit(initial_confidence, o, "initial_confidence");
  require_unit(hit_gain, o, "hit_gain");
  require_positive(miss_half_life, o, "miss_half_life");
  require_positive(unseen_half_life, o, "unseen_half_life");
  require_unit(delete_below, o, "delete_below");
  require(initial_confidence >= delete_below, o, "initial_confidence", "must be >= delete_below");
  require(min_hits >= 1, o, "min_hits", "must be >= 1");
  require(max_tracks >= 1, o, "max_tracks", "must be >= 1");
}

ObstacleKind ObstacleTrack::kind() const {
  const int opp = kind_votes[static_cast<std::size_t>(ObstacleKind::opponent)];
  const int mate = kind_votes[static_cast<std::size_t>(ObstacleKind::teammate)];
  if (opp == 0 && mate == 0) return ObstacleKind::unknown;
  return mate > opp ? ObstacleKind::teammate : ObstacleKind::opponent;
}

ObstacleTracker::ObstacleTracker(const ObstacleTrackerParams& params) : params_(params) {
  params_.validate();
}

void ObstacleTracker::predict_track(ObstacleTrack& t, double dt) const {
  if (dt <= 0.0) return;
  // Constant velocity: x' = F x, P' = F P F^T + Q with F = [I dt*I; 0 I] (state x, y, vx, vy).
  // Written out: the zero and one entries of F add nothing, and each remaining entry is one
  // multiply and add, so these are the same roundings (bit for bit, without FMA contraction) as
  // Eigen's full 4x4 products, at a fraction of the cost (this runs for every track of every
  // robot in every frame).
  const double qa = params_.acceleration_noise;
  const double q_pp = qa * dt * dt * dt / 3.0, q_pv = qa * dt * dt / 2.0, q_vv = qa * dt;
  t.x(0) = t.x(0) + dt * t.x(2);
  t.x(1) = t.x(1) + dt * t.x(3);
  Eigen::Matrix4d& p = t.p;
  // A = F P: rows 0 and 1 gain dt times rows 2 and 3.
  for (int c = 0; c < 4; ++c) {
    p(0, c) = p(0, c) + dt * p(2, c);
    p(1, c) = p(1, c) + dt * p(3, c);
  }
  // A F^T: columns 0 and 1 gain dt times columns 2 and 3.
  for (int r = 0; r < 4; ++r) {
    p(r, 0) = p(r, 0) + dt * p(r, 2);
    p(r, 1) = p(r, 1) + dt * p(r, 3);
  }
  p(0, 0) += q_pp;
  p(1, 1) += q_pp;
  p(0, 2) += q_pv;
  p(2, 0) += q_pv;
  p(1, 3) += q_pv;
  p(3, 1) += q_pv;
  p(2, 2) += q_vv;
  p(3, 3) += q_vv;
  detail::symmetrize(p);
}

void ObstacleTracker::update_heading(ObstacleTrack& t, const std::optional<double>& facing) const {
  const Vec2 v = t.velocity();
  const double speed = v.norm();
  const double speed_stddev = std::sqrt(std::max(0.0, 0.5 * (t.p(2, 2) + t.p(3, 3))));
  if (speed > params_.moving_speed_threshold &&
      speed > params_.moving_significance * speed_stddev) {
    t.heading = v.angle();
  } else if (facing && std::isfinite(*facing)) {
    t.heading = detail::wrap_angle(*facing);
  }
}

bool ObstacleTracker::update(double now, std::span<const ObstacleMeasurement> measurements,
                             const Pose2& observer, const std::optional<FieldOfView>& fov) {
  if (!std::isfinite(now) || (time_ != kNever && now < time_)) return false;
  const double dt = time_ == kNever ? 0.0 : now - time_;
  time_ = now;
  for (ObstacleTrack& t : tracks_) predict_track(t, dt);
  select_usable(measurements);
  associate(measurements);
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    ObstacleTrack& t = tracks_[i];
    if (meas_of_track_[i] < 0) {
      decay_unmatched(t, dt, observer, fov);
    } else {
      correct_track(t, measurements[static_cast<std::size_t>(meas_of_track_[i])], now);
    }
  }
  start_tracks(measurements, now);
  prune_tracks();
  return true;
}

double ObstacleTracker::measurement_variance(const ObstacleMeasurement& m) const {
  const double sigma =
      params_.measurement_stddev_base + params_.measurement_stddev_per_metre * m.distance;
  return sigma * sigma + m.extra_variance;
}

void ObstacleTracker::select_usable(std::span<const ObstacleMeasurement> measurements) {
  std::vector<std::size_t>& usable = usable_;
  usable.clear();
  for (std::size_t j = 0; j < measurements.size(); ++j) {
    const ObstacleMeasurement& m = measurements[j];
    if (is_finite(m.position) && std::isfinite(m.distance) && m.distance >= 0.0 &&
        std::isfinite(m.extra_variance) && m.extra_variance >= 0.0) {
      usable.push_back(j);
    }
  }
}

void ObstacleTracker::associate(std::span<const ObstacleMeasurement> measurements) {
  // Greedy nearest-neighbour association inside the gate.
  // (tentative?, d2, track, measurement): confirmed tracks choose first.
  std::vector<std::tuple<bool, double, std::size_t, std::size_t>>& pairs = pairs_;
  pairs.clear();
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const Eigen::Matrix2d p_pos = tracks_[i].p.topLeftCorner<2, 2>();
    for (std::size_t j : usable_) {
      const Vec2 y = measurements[j].position - tracks_[i].position();
      if (y.norm() > params_.max_association_distance) continue;
      const Eigen::Matrix2d s =
          p_pos + measurement_variance(measurements[j]) * Eigen::Matrix2d::Identity();
      const Eigen::Vector2d yv(y.x, y.y);
      const double d2 = yv.dot(s.inverse() * yv);
      if (d2 <= params_.gate_mahalanobis2) {
        pairs.emplace_back(tracks_[i].hits < params_.min_hits, d2, i, j);
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  meas_of_track_.assign(tracks_.size(), -1);
  meas_used_.assign(measurements.size(), false);
  for (const auto& [tentative, d2, i, j] : pairs) {
    if (meas_of_track_[i] >= 0 || meas_used_[j]) continue;
    meas_of_track_[i] = static_cast<int>(j);
    meas_used_[j] = true;
  }
}

void ObstacleTracker::decay_unmatched(ObstacleTrack& t, double dt, const Pose2& observer,
                                      const std::optional<FieldOfView>& fov) const {
  bool missed_in_view = false;
  if (fov) missed_in_view = fov->contains(observer.to_local(t.position()));
  const double h = missed_in_view ? params_.miss_half_life : params_.unseen_half_life;
  t.confidence *= std::exp2(-dt / h);
  update_heading(t, std::nullopt);
}

void ObstacleTracker::correct_track(ObstacleTrack& t, const ObstacleMeasurement& m,
                                    double now) const {
  const double r = measurement_variance(m);
  const Eigen::Vector2d y = Eigen::Vector2d(m.position.x, m.position.y) - t.x.head<2>();
  const Eigen::Matrix2d s = t.p.topLeftCorner<2, 2>() + r * Eigen::Matrix2d::Identity();
  const Eigen::Matrix<double, 4, 2> k = t.p.leftCols<2>() * s.inverse();
  t.x += k * y;
  Eigen::Matrix<double, 2, 4> hm = Eigen::Matrix<double, 2, 4>::Zero();
  hm(0, 0) = hm(1, 1) = 1.0;
  const Eigen::Matrix4d i_kh = Eigen::Matrix4d::Identity() - k * hm;
  t.p = i_kh * t.p * i_kh.transpose() + r * (k * k.transpose());
  detail::symmetrize(t.p);
  const double speed = t.velocity().norm();
  if (speed > params_.max_speed) t.x.tail<2>() *= params_.max_speed / speed;
  ++t.hits;
  t.confidence += params_.hit_gain * (1.0 - t.confidence);
  t.last_seen = now;
  ++t.kind_votes[static_cast<std::size_t>(m.kind)];
  update_heading(t, m.facing);
}

void ObstacleTracker::start_tracks(std::span<const ObstacleMeasurement> measurements, double now) {
  // New tracks from unassociated measurements (in measurement order: deterministic ids).
  for (std::size_t j : usable_) {
    if (meas_used_[j]) continue;
    const ObstacleMeasurement& m = measurements[j];
    ObstacleTrack t;
    t.id = next_id_++;
    t.x << m.position.x, m.position.y, 0.0, 0.0;
    const double pv = measurement_variance(m);
    const double vv = params_.initial_velocity_stddev * params_.initial_velocity_stddev;
    t.p.setZero();
    t.p.diagonal() << pv, pv, vv, vv;
    t.heading = params_.default_heading;
    if (m.facing && std::isfinite(*m.facing)) t.heading = detail::wrap_angle(*m.facing);
    t.confidence = params_.initial_confidence;
    t.hits = 1;
    t.last_seen = now;
    ++t.kind_votes[static_cast<std::size_t>(m.kind)];
    tracks_.push_back(t);
  }
}

void ObstacleTracker::prune_tracks() {
  // Delete weak tracks and duplicates, then enforce the track limit.
  std::erase_if(tracks_,
                [&](const ObstacleTrack& t) { return t.confidence < params_.delete_below; });
  const double dup2 = params_.duplicate_distance * params_.duplicate_distance;
  std::vector<bool>& drop = drop_;
  drop.assign(tracks_.size(), false);
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    for (std::size_t j = i + 1; j < tracks_.size(); ++j) {
      if (drop[i] || drop[j]) continue;
      if ((tracks_[i].position() - tracks_[j].position()).squared_norm() > dup2) continue;
      // tracks_ is in creation order: j is newer; it loses ties.
      drop[tracks_[i].confidence >= tracks_[j].confidence ? j : i] = true;
    }
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (!drop[i]) tracks_[kept++] = std::move(tracks_[i]);
  }
  tracks_.resize(kept);
  if (tracks_.size() > params_.max_tracks) {
    std::vector<ObstacleTrack> sorted = tracks_;
    small_stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) {
      if (a.confidence != b.confidence) return a.confidence > b.confidence;
      return a.id < b.id;
    });
    sorted.resize(params_.max_tracks);
    std::sort(sorted.begin(), sorted.end(),
              [](const auto& a, const auto& b) { return a.id < b.id; });
    tracks_ = std::move(sorted);
  }
}

std::vector<ObstacleBelief> ObstacleTracker::reported() const {
  std::vector<ObstacleBelief> out;
  reported(out);
  return out;
}

void ObstacleTracker::reported(std::vector<ObstacleBelief>& out) const {
  out.clear();
  for (const ObstacleTrack& t : tracks_) {
    if (t.hits < params_.min_hits) continue;
    const ObstacleKind kind = t.kind();
    if (kind == ObstacleKind::teammate) continue;
    ObstacleBelief b;
    b.position = t.position();
    b.velocity = t.velocity();
    b.heading = t.heading;
    b.confidence = t.confidence;
    b.kind = kind;
    b.track_id = t.id;
    b.last_seen = t.last_seen;
    out.push_back(b);
  }
}

}  // namespace tacit
