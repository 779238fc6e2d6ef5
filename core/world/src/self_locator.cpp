#include "tacit/core/self_locator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "angles.hpp"
#include "fast_trig.hpp"
#include "param_check.hpp"
#include "tacit/core/fast_normal.hpp"

namespace tacit {
namespace {
constexpr double kPi = 3.141592653589793;
}

void SelfLocatorParams::validate() const {
  using namespace detail;
  const char* o = "SelfLocatorParams";
  require(particle_count >= 1, o, "particle_count", "must be >= 1");
  require_non_negative(translation_noise, o, "translation_noise");
  require_non_negative(rotation_noise, o, "rotation_noise");
  require_non_negative(translation_per_rotation, o, "translation_per_rotation");
  require_non_negative(rotation_per_translation, o, "rotation_per_translation");
  require_non_negative(min_translation_stddev, o, "min_translation_stddev");
  require_non_negative(min_rotation_stddev, o, "min_rotation_stddev");
  require_positive(range_stddev_base, o, "range_stddev_base");
  require_non_negative(range_stddev_per_metre, o, "range_stddev_per_metre");
  require_positive(bearing_stddev, o, "bearing_stddev");
  require_unit(resample_ess_fraction, o, "resample_ess_fraction");
  require_non_negative(roughening_position_stddev, o, "roughening_position_stddev");
  require_non_negative(roughening_heading_stddev, o, "roughening_heading_stddev");
  require_unit(injection_likelihood_threshold, o, "injection_likelihood_threshold");
  require_unit(max_injection_fraction, o, "max_injection_fraction");
  require(std::isfinite(likelihood_smoothing) && likelihood_smoothing > 0.0 &&
              likelihood_smoothing <= 1.0,
          o, "likelihood_smoothing", "must be in (0, 1]");
  require_non_negative(template_position_stddev, o, "template_position_stddev");
  require_non_negative(template_heading_stddev, o, "template_heading_stddev");
  require_non_negative(initial_position_stddev, o, "initial_position_stddev");
  require_non_negative(initial_heading_stddev, o, "initial_heading_stddev");
  require_positive(confidence_position_stddev, o, "confidence_position_stddev");
  require_positive(confidence_heading_stddev, o, "confidence_heading_stddev");
}

SelfLocator::SelfLocator(const SelfLocatorParams& params, const FieldDimensions& field,
                         const Pose2& initial, Rng& rng)
    : params_(params),
      field_(field),
      carpet_x_(field.half_length() + field.border),
      carpet_y_(field.half_width() + field.border),
      landmarks_(field_landmarks(field)) {
  params_.validate();
  if (!is_finite(initial.position) || !std::isfinite(initial.heading)) {
    throw std::invalid_argument("SelfLocator: initial pose must be finite");
  }
  initialise_around(initial, rng);
}

void SelfLocator::set_direction(std::size_t i) {
  const double h = particles_[i].pose.heading;
  dir_[i] = {std::cos(h), std::sin(h)};
}

void SelfLocator::initialise_around(const Pose2& pose, Rng& rng) {
  const std::size_t n = params_.particle_count;
  particles_.assign(n, Particle{});
  dir_.assign(n, Vec2{1.0, 0.0});
  for (std::size_t i = 0; i < n; ++i) {
    Particle& p = particles_[i];
    p.pose.position.x = fast_normal(rng, pose.position.x, params_.initial_position_stddev);
    p.pose.position.y = fast_normal(rng, pose.position.y, params_.initial_position_stddev);
    p.pose.heading = fast_normal(rng, pose.heading, params_.initial_heading_stddev);
    clamp_to_carpet(p.pose);
    p.weight = 1.0 / static_cast<double>(n);
    set_direction(i);
  }
  smoothed_likelihood_ = 1.0;
}

void SelfLocator::initialise_own_half(Rng& rng) {
  const std::size_t n = params_.particle_count;
  particles_.assign(n, Particle{});
  dir_.assign(n, Vec2{1.0, 0.0});
  for (std::size_t i = 0; i < n; ++i) {
    Particle& p = particles_[i];
    p.pose.position.x = rng.uniform(-field_.half_length(), 0.0);
    p.pose.position.y = rng.uniform(-field_.half_width(), field_.half_width());
    p.pose.heading = rng.uniform(-kPi, kPi);
    clamp_to_carpet(p.pose);
    p.weight = 1.0 / static_cast<double>(n);
    set_direction(i);
  }
  smoothed_likelihood_ = 1.0;
}

void SelfLocator::predict(const Odometry& odo, Rng& rng) {
  const double trans = std::hypot(odo.dx, odo.dy);
  const double rot = std::abs(odo.dtheta);
  const double s_xy = params_.translation_noise * trans + params_.translation_per_rotation * rot +
                      params_.min_translation_stddev;
  const double s_th = params_.rotation_noise * rot + params_.rotation_per_translation * trans +
                      params_.min_rotation_stddev;
  // The generator's state in a local copy (registers) for the loop; see fast_normal_local.
  Rng local = rng;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    Particle& p = particles_[i];
    Vec2& d = dir_[i];
    const double sx = odo.dx + s_xy * fast_normal_local(local, rng);
    const double sy = odo.dy + s_xy * fast_normal_local(local, rng);
    const double turn = odo.dtheta + s_th * fast_normal_local(local, rng);
    p.pose.position += Vec2{d.x * sx - d.y * sy, d.y * sx + d.x * sy};
    p.pose.heading += turn;
    detail::rotate_by_small_angle(d.x, d.y, turn);
    clamp_to_carpet(p.pose);
  }
  rng = local;
}

std::size_t SelfLocator::update(std::span<const LandmarkObservation> observations, Rng& rng) {
  used_.clear();
  where_.clear();
  seen_dir_.clear();
  for (const LandmarkObservation& o : observations) {
    const Landmark* l = find_landmark(landmarks_, o.id);
    if (!l || !std::isfinite(o.range) || !std::isfinite(o.bearing) || o.range < 0.0) continue;
    used_.push_back(o);
    where_.push_back(l->position);
    seen_dir_.push_back({std::cos(o.bearing), std::sin(o.bearing)});
  }
  if (used_.empty()) return 0;
  const std::span<const LandmarkObservation> used(used_);
  const double n_obs = static_cast<double>(used.size());
  const double inv_bearing = 1.0 / params_.bearing_stddev;

  log_like_.resize(particles_.size());
  double frame_likelihood = 0.0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const Vec2 pos = particles_[i].pose.position;
    const Vec2 d = dir_[i];
    double e = 0.0;
    for (std::size_t k = 0; k < used.size(); ++k) {
      // Landmark in the particle's frame; r^ its range, the bearing error the angle from the
      // expected to the observed direction (= wrap(b - b^)).
      const Vec2 w = where_[k] - pos;
      const Vec2 rel{d.x * w.x + d.y * w.y, d.x * w.y - d.y * w.x};
      const double r_hat = std::sqrt(rel.x * rel.x + rel.y * rel.y);
      const double s_r = params_.range_stddev_base + params_.range_stddev_per_metre * r_hat;
      const double er = (used[k].range - r_hat) / s_r;
      const Vec2 u = seen_dir_[k];
      const double eb =
          detail::fast_atan2(rel.x * u.y - rel.y * u.x, rel.x * u.x + rel.y * u.y) * inv_bearing;
      e += er * er + eb * eb;
    }
    log_like_[i] = -0.5 * e;
    frame_likelihood += particles_[i].weight * std::exp(-0.5 * e / n_obs);
  }
  const double a = params_.likelihood_smoothing;
  smoothed_likelihood_ = a * frame_likelihood + (1.0 - a) * smoothed_likelihood_;

  const double max_ll = *std::max_element(log_like_.begin(), log_like_.end());
  double sum = 0.0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    particles_[i].weight *= std::exp(log_like_[i] - max_ll);
    sum += particles_[i].weight;
  }
  const double uniform = 1.0 / static_cast<double>(particles_.size());
  double sum_sq = 0.0;
  for (Particle& p : particles_) {
    p.weight = (sum > 0.0 && std::isfinite(sum)) ? p.weight / sum : uniform;
    sum_sq += p.weight * p.weight;
  }
  const double ess = 1.0 / sum_sq;

  const double thr = params_.injection_likelihood_threshold;
  const double inject = smoothed_likelihood_ < thr
                            ? params_.max_injection_fraction * (1.0 - smoothed_likelihood_ / thr)
                            : 0.0;
  if (ess < params_.resample_ess_fraction * static_cast<double>(particles_.size()) ||
      inject > 0.0) {
    resample(rng, used, inject);
  }
  return used.size();
}

void SelfLocator::resample(Rng& rng, std::span<const LandmarkObservation> used,
                           double inject_fraction) {
  const std::size_t n = particles_.size();
  const double step = 1.0 / static_cast<double>(n);
  next_particles_.clear();
  next_dir_.clear();
  const double r = rng.uniform() * step;
  double c = particles_[0].weight;
  std::size_t i = 0;
  for (std::size_t m = 0; m < n; ++m) {
    const double u = r + static_cast<double>(m) * step;
    while (u > c && i + 1 < n) c += particles_[++i].weight;
    Particle p = particles_[i];
    Vec2 d = dir_[i];
    p.pose.position.x = fast_normal(rng, p.pose.position.x, params_.roughening_position_stddev);
    p.pose.position.y = fast_normal(rng, p.pose.position.y, params_.roughening_position_stddev);
    const double jitter = fast_normal(rng, 0.0, params_.roughening_heading_stddev);
    p.pose.heading += jitter;
    detail::rotate_by_small_angle(d.x, d.y, jitter);
    clamp_to_carpet(p.pose);
    p.weight = step;
    next_particles_.push_back(p);
    next_dir_.push_back(d);
  }
  particles_.swap(next_particles_);
  dir_.swap(next_dir_);
  const auto injected = static_cast<std::size_t>(inject_fraction * static_cast<double>(n) + 0.5);
  for (std::size_t k = 0; k < injected; ++k) {
    Pose2 h;
    if (!make_hypothesis(used, rng, h)) break;
    const auto slot = static_cast<std::size_t>(rng.uniform_int(n));
    particles_[slot].pose = h;
    set_direction(slot);
  }
}

bool SelfLocator::make_hypothesis(std::span<const LandmarkObservation> used, Rng& rng,
                                  Pose2& out) const {
  if (used.empty()) return false;
  const auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng.uniform_int(n)); };
  const std::size_t i = pick(used.size());
  const Landmark* li = find_landmark(landmarks_, used[i].id);
  const Vec2 ri = Vec2::from_polar(used[i].range, used[i].bearing);
  double heading = 0.0;
  bool determined = false;
  if (used.size() >= 2) {
    std::size_t j = pick(used.size() - 1);
    if (j >= i) ++j;
    const Landmark* lj = find_landmark(landmarks_, used[j].id);
    const Vec2 rj = Vec2::from_polar(used[j].range, used[j].bearing);
    const Vec2 d_rel = rj - ri;
    const Vec2 d_field = lj->position - li->position;
    if (d_rel.norm() > 0.1 && d_field.norm() > 0.1) {
      heading = d_field.angle() - d_rel.angle();
      determined = true;
    }
  }
  if (!determined) heading = rng.uniform(-kPi, kPi);
  heading = fast_normal(rng, heading, params_.template_heading_stddev);
  out.heading = detail::wrap_angle(heading);
  out.position = li->position - ri.rotated(out.heading);
  out.position.x = fast_normal(rng, out.position.x, params_.template_position_stddev);
  out.position.y = fast_normal(rng, out.position.y, params_.template_position_stddev);
  clamp_to_carpet(out);
  return true;
}

PoseEstimate SelfLocator::estimate() const {
  PoseEstimate e;
  Vec2 mean;
  double c = 0.0, s = 0.0, wsum = 0.0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const Particle& p = particles_[i];
    mean += p.pose.position * p.weight;
    c += p.weight * dir_[i].x;
    s += p.weight * dir_[i].y;
    wsum += p.weight;
  }
  if (!(wsum > 0.0)) return e;
  mean = mean / wsum;
  double var = 0.0;
  for (const Particle& p : particles_) var += p.weight * (p.pose.position - mean).squared_norm();
  var = 0.5 * var / wsum;
  const double r_len = std::hypot(c, s) / wsum;
  e.pose.position = mean;
  e.pose.heading = std::atan2(s, c);
  e.position_variance = var;
  e.heading_variance =
      r_len > 0.0 ? -2.0 * std::log(std::min(1.0, r_len)) : std::numeric_limits<double>::infinity();
  const double sp2 = params_.confidence_position_stddev * params_.confidence_position_stddev;
  const double sh2 = params_.confidence_heading_stddev * params_.confidence_heading_stddev;
  e.confidence = sp2 / (sp2 + e.position_variance) *
                 (std::isfinite(e.heading_variance) ? sh2 / (sh2 + e.heading_variance) : 0.0);
  return e;
}

}  // namespace tacit
