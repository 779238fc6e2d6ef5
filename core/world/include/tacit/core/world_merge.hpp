#pragma once
// f: DWM_t = f(TLM_1..TLM_{n-1}, LM_t). merge_world_model() is the function implementing f.
//
// Contributions (the LM and every TLM) are ordered by robot id before anything is summed, so
// every robot that holds the same models computes a bit-identical DWM, whichever of them is its
// own LM and in whatever order the teammates are passed. A model's weight is its confidence:
// local_model_confidence for the LM, TeammateModel::confidence for a TLM.
//
// team: LM.self plus each teammate's state (robot id taken from the model), sorted by robot id.
//
// obstacles: all obstacles of all models, weight w = obstacle confidence * model confidence;
// dropped: kind teammate, w < min_obstacle_weight, or within teammate_exclusion_radius of a team
// member's pose (ourselves as seen by others, or a teammate mistaken for an opponent; members
// that are penalised or never heard of are not used: their pose is not on the field). The rest
// are clustered with dbscan(obstacle_eps, obstacle_min_pts) in contribution order; each cluster
// becomes one obstacle: position and velocity = w-weighted means, heading = w-weighted circular
// mean, confidence = 1 - prod(1 - w) (independent detections), last_seen = max, kind opponent,
// track_id -1. Output order = cluster number (first appearance in contribution order).
//
// ball: the valid ball beliefs (each model's ball, already predicted to now by Psi / delta),
// weight w = ball confidence * model confidence, w > min_ball_weight. Outliers are removed by
// keeping the largest consistent group: for each belief i the group G_i = { j : |b_j - b_i| <=
// ball_consistency_radius }; the group with the largest total weight wins (ties: the lower
// contribution index). The DWM ball is the w-weighted average of G's positions and velocities;
// confidence = max w in G; position_variance = sum(w^2 var) / (sum w)^2; last_seen = max.
// No belief left: ball.valid = false.
#include <cstddef>
#include <span>
#include <vector>

#include "tacit/core/world_types.hpp"

namespace tacit {

struct MergeParams {
  double local_model_confidence = 1.0;     ///< weight of the own LM, [0, 1]
  double teammate_exclusion_radius = 0.4;  ///< m around team poses: obstacles there are us
  double obstacle_eps = 0.5;               ///< m, DBSCAN neighbourhood radius
  std::size_t obstacle_min_pts = 1;        ///< DBSCAN min_pts (1: one sighting is enough)
  double min_obstacle_weight = 0.02;
  double ball_consistency_radius = 0.75;  ///< m
  double min_ball_weight = 0.0;           ///< beliefs with weight <= this are ignored
  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

/// f. Preconditions: params valid, lm.self.robot >= 1 and distinct from every teammate's robot
/// id, teammate ids distinct and >= 1 (each TeammateModel::robot must equal its state.robot or
/// the state.robot may be 0), all models predicted to (about) lm.time. Violations throw
/// std::invalid_argument. Non-finite obstacle or ball values in a model are skipped (not merged).
DistributedWorldModel merge_world_model(const LocalModel& lm,
                                        std::span<const TeammateModel> teammates,
                                        const MergeParams& params = {});

/// The ball of f alone: merge_world_model(lm, teammates, params).ball, without the team and the
/// obstacles (for a robot that needs only the merged ball). Same preconditions and exceptions
/// (the messages name merge_world_ball).
BallBelief merge_world_ball(const LocalModel& lm, std::span<const TeammateModel> teammates,
                            const MergeParams& params = {});

/// One weighted ball belief, as merge_world_model() sees it (exposed for tests and tools).
struct WeightedBall {
  BallBelief ball;
  double weight = 0.0;
};

/// The ball part of f: largest consistent group, then weighted average (see above). Input order
/// is the tie-break order. Beliefs that are invalid, non-finite or with weight <= min_ball_weight
/// are skipped. Returns an invalid belief if none is left.
BallBelief merge_balls(std::span<const WeightedBall> beliefs, const MergeParams& params);

/// One weighted obstacle, as merge_world_model() sees it.
struct WeightedObstacle {
  ObstacleBelief obstacle;
  double weight = 0.0;
};

/// The obstacle part of f after filtering: DBSCAN + weighted cluster merge (see above).
std::vector<ObstacleBelief> merge_obstacles(std::span<const WeightedObstacle> obstacles,
                                            const MergeParams& params);

}  // namespace tacit
