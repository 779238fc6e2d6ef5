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

void SelfLocator::resize(std::size_t n) {
  for (std::vector<double>* v : {&x_, &y_, &h_, &w_, &c_, &s_}) v->assign(n, 0.0);
}

void SelfLocator::set_particle(std::size_t i, const Pose2& pose) {
  Pose2 p = pose;
  clamp_to_carpet(p);
  x_[i] = p.position.x;
  y_[i] = p.position.y;
  h_[i] = p.heading;
  c_[i] = std::cos(p.heading);
  s_[i] = std::sin(p.heading);
}

std::vector<Particle> SelfLocator::particles() const {
  std::vector<Particle> out(x_.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {{{x_[i], y_[i]}, h_[i]}, w_[i]};
  return out;
}

void SelfLocator::initialise_around(const Pose2& pose, Rng& rng) {
  const std::size_t n = params_.particle_count;
  resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    Pose2 p;
    p.position.x = fast_normal(rng, pose.position.x, params_.initial_position_stddev);
    p.position.y = fast_normal(rng, pose.position.y, params_.initial_position_stddev);
    p.heading = fast_normal(rng, pose.heading, params_.initial_heading_stddev);
    set_particle(i, p);
    w_[i] = 1.0 / static_cast<double>(n);
  }
  smoothed_likelihood_ = 1.0;
}

void SelfLocator::initialise_own_half(Rng& rng) {
  const std::size_t n = params_.particle_count;
  resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    Pose2 p;
    p.position.x = rng.uniform(-field_.half_length(), 0.0);
    p.position.y = rng.uniform(-field_.half_width(), field_.half_width());
    p.heading = rng.uniform(-kPi, kPi);
    set_particle(i, p);
    w_[i] = 1.0 / static_cast<double>(n);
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
  // Two passes with the arithmetic of one loop (the same values bit for bit): the draws are a
  // serial chain through the generator (its state in a local copy, see fast_normal_local); the
  // motion is independent per particle and runs in SIMD lanes (omp simd: each lane performs the
  // scalar code's IEEE operations in its order; no FMA on the baseline x86-64 target).
  const std::size_t n = x_.size();
  step_x_.resize(n);
  step_y_.resize(n);
  turn_.resize(n);
  double max_turn = 0.0;
  Rng local = rng;
  for (std::size_t i = 0; i < n; ++i) {
    step_x_[i] = odo.dx + s_xy * fast_normal_local(local, rng);
    step_y_[i] = odo.dy + s_xy * fast_normal_local(local, rng);
    const double turn = odo.dtheta + s_th * fast_normal_local(local, rng);
    turn_[i] = turn;
    max_turn = std::max(max_turn, std::abs(turn));
  }
  rng = local;
  double* const x = x_.data();
  double* const y = y_.data();
  double* const h = h_.data();
  double* const c = c_.data();
  double* const s = s_.data();
  const double* const sx = step_x_.data();
  const double* const sy = step_y_.data();
  const double* const turn = turn_.data();
  const double cx = carpet_x_, cy = carpet_y_;
  if (max_turn <= detail::kSmallTurn) {
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) {
      const double dx = c[i], dy = s[i];
      const double px = x[i] + (dx * sx[i] - dy * sy[i]);
      const double py = y[i] + (dy * sx[i] + dx * sy[i]);
      h[i] += turn[i];
      detail::rotate_by_small_turn(c[i], s[i], turn[i]);
      x[i] = px < -cx ? -cx : (cx < px ? cx : px);  // std::clamp's comparisons, branch-free
      y[i] = py < -cy ? -cy : (cy < py ? cy : py);
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const double dx = c[i], dy = s[i];
      x[i] = std::clamp(x[i] + (dx * sx[i] - dy * sy[i]), -cx, cx);
      y[i] = std::clamp(y[i] + (dy * sx[i] + dx * sy[i]), -cy, cy);
      h[i] += turn[i];
      detail::rotate_by_small_angle(c[i], s[i], turn[i]);
    }
  }
  for (std::size_t i = 0; i < n; ++i) h[i] = wrap_heading(h[i]);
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
  const double r_base = params_.range_stddev_base, r_per_m = params_.range_stddev_per_metre;

  // e_i = sum over the observations k of ((r - r^)/sigma_r)^2 + (bearing error / sigma_b)^2,
  // accumulated in k order for every particle (observation outer, particles in SIMD lanes).
  const std::size_t n = x_.size();
  error_.assign(n, 0.0);
  double* const e = error_.data();
  const double* const x = x_.data();
  const double* const y = y_.data();
  const double* const c = c_.data();
  const double* const s = s_.data();
  for (std::size_t k = 0; k < used.size(); ++k) {
    const Vec2 at = where_[k];
    const Vec2 u = seen_dir_[k];
    const double range = used[k].range;
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) {
      // Landmark in the particle's frame; r^ its range, the bearing error the angle from the
      // expected to the observed direction (= wrap(b - b^)).
      const double wx = at.x - x[i], wy = at.y - y[i];
      const double rx = c[i] * wx + s[i] * wy, ry = c[i] * wy - s[i] * wx;
      const double r_hat = std::sqrt(rx * rx + ry * ry);
      const double s_r = r_base + r_per_m * r_hat;
      const double er = (range - r_hat) / s_r;
      const double eb = detail::fast_atan2(rx * u.y - ry * u.x, rx * u.x + ry * u.y) * inv_bearing;
      e[i] += er * er + eb * eb;
    }
  }
  double frame_likelihood = 0.0;
  double max_ll = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    frame_likelihood += w_[i] * std::exp(-0.5 * e[i] / n_obs);
    e[i] *= -0.5;  // the log likelihood
    max_ll = std::max(max_ll, e[i]);
  }
  const double a = params_.likelihood_smoothing;
  smoothed_likelihood_ = a * frame_likelihood + (1.0 - a) * smoothed_likelihood_;

  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    w_[i] *= std::exp(e[i] - max_ll);
    sum += w_[i];
  }
  const double uniform = 1.0 / static_cast<double>(n);
  double sum_sq = 0.0;
  for (double& w : w_) {
    w = (sum > 0.0 && std::isfinite(sum)) ? w / sum : uniform;
    sum_sq += w * w;
  }
  const double ess = 1.0 / sum_sq;

  const double thr = params_.injection_likelihood_threshold;
  const double inject = smoothed_likelihood_ < thr
                            ? params_.max_injection_fraction * (1.0 - smoothed_likelihood_ / thr)
                            : 0.0;
  if (ess < params_.resample_ess_fraction * static_cast<double>(n) || inject > 0.0) {
    resample(rng, used, inject);
  }
  return used.size();
}

void SelfLocator::resample(Rng& rng, std::span<const LandmarkObservation> used,
                           double inject_fraction) {
  const std::size_t n = x_.size();
  const double step = 1.0 / static_cast<double>(n);
  for (std::vector<double>* v : {&next_x_, &next_y_, &next_h_, &next_c_, &next_s_}) v->resize(n);
  const double r = rng.uniform() * step;
  double cum = w_[0];
  std::size_t i = 0;
  for (std::size_t m = 0; m < n; ++m) {
    const double u = r + static_cast<double>(m) * step;
    while (u > cum && i + 1 < n) cum += w_[++i];
    Pose2 p{{x_[i], y_[i]}, h_[i]};
    double dc = c_[i], ds = s_[i];
    p.position.x = fast_normal(rng, p.position.x, params_.roughening_position_stddev);
    p.position.y = fast_normal(rng, p.position.y, params_.roughening_position_stddev);
    const double jitter = fast_normal(rng, 0.0, params_.roughening_heading_stddev);
    p.heading += jitter;
    detail::rotate_by_small_angle(dc, ds, jitter);
    clamp_to_carpet(p);
    next_x_[m] = p.position.x;
    next_y_[m] = p.position.y;
    next_h_[m] = p.heading;
    next_c_[m] = dc;
    next_s_[m] = ds;
  }
  x_.swap(next_x_);
  y_.swap(next_y_);
  h_.swap(next_h_);
  c_.swap(next_c_);
  s_.swap(next_s_);
  std::fill(w_.begin(), w_.end(), step);
  const auto injected = static_cast<std::size_t>(inject_fraction * static_cast<double>(n) + 0.5);
  for (std::size_t k = 0; k < injected; ++k) {
    Pose2 hyp;
    if (!make_hypothesis(used, rng, hyp)) break;
    const auto slot = static_cast<std::size_t>(rng.uniform_int(n));
    set_particle(slot, hyp);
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
  for (std::size_t i = 0; i < x_.size(); ++i) {
    mean.x += x_[i] * w_[i];
    mean.y += y_[i] * w_[i];
    c += w_[i] * c_[i];
    s += w_[i] * s_[i];
    wsum += w_[i];
  }
  if (!(wsum > 0.0)) return e;
  mean = mean / wsum;
  double var = 0.0;
  for (std::size_t i = 0; i < x_.size(); ++i) {
    var += w_[i] * (Vec2{x_[i], y_[i]} - mean).squared_norm();
  }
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
