#include "tacit/soccer/team_agent_adapter.hpp"

#include <stdexcept>

#include "tacit/core/roles.hpp"
#include "tacit/core/team_agent.hpp"

namespace tacit::soccer {
namespace {

std::string role_label(RoleId id) {
  const auto r = role_from_id(id);
  return r ? std::string(tacit::to_string(*r)) : std::string("-");
}

/// A TeamAgent behind its packet path: the same code a tacitd runs per tick (DaemonCore).
class TeamAgentAdapter final : public MatchAgent {
 public:
  TeamAgentAdapter(const AgentConfig& config, std::uint64_t seed, Channel& channel)
      : agent_(config, seed),
        endpoint_(agent_),
        path_(PacketPathConfig::for_agent(config, kEventMaxBytes), channel, endpoint_) {}

  void receive(double now) override { path_.receive(now); }

  const AgentOutput& tick(double now, const PerceptionFrame& frame, GameState state,
                          int team_packets_used) override {
    output_ = agent_.tick(now, frame, state, team_packets_used);
    return output_;
  }

  const AgentOutput& perceive(double /*now*/, const PerceptionFrame& frame, GameState /*state*/,
                              int /*team_packets_used*/) override {
    agent_.perceive(frame);
    output_.event_to_send.reset();  // role, target and team roles: as the last tick left them
    return output_;
  }

  void send(double now) override {
    if (output_.event_to_send) path_.send(*output_.event_to_send, now);
    output_.event_to_send.reset();
  }

  const PacketPathCounters* packet_counters() const override { return &path_.counters(); }

  std::optional<std::uint64_t> inputs_digest() const override {
    if (traits_of(agent_.config().mode).inputs != CoordinationInputs::shared_records)
      return std::nullopt;
    return agent_.shared_inputs_digest();
  }

  AgentBelief belief() const override {
    const LocalModel& lm = agent_.local_model();
    AgentBelief b;
    b.pose = lm.self.pose;
    if (lm.ball.valid) {
      b.ball_valid = true;
      b.ball = lm.ball.position;
      b.ball_velocity = lm.ball.velocity;
    } else if (agent_.world().ball.valid) {  // the team ball when the own one is lost
      b.ball_valid = true;
      b.ball = agent_.world().ball.position;
      b.ball_velocity = agent_.world().ball.velocity;
    }
    b.obstacles = lm.obstacles;
    b.team = agent_.world().team;
    return b;
  }

  SnapshotScene scene(const FieldDimensions& field) const override {
    SnapshotScene s;
    s.field = field;
    const DistributedWorldModel& dwm = agent_.world();
    const TeamAssignment& a = agent_.assignment();
    const RobotId self = agent_.config().robot;
    for (const AgentState& st : dwm.team) {
      const AgentAssignment* aa = a.find(st.robot);
      const RoleId role = aa && aa->role ? to_role_id(aa->role) : st.role;
      const Pose2 pose = st.robot == self ? agent_.local_model().self.pose : st.pose;
      s.teammates.push_back({st.robot, pose, role_label(role), st.robot == self, st.active});
      if (aa && aa->role) s.targets.push_back({aa->target, role_label(to_role_id(aa->role))});
    }
    s.ball_valid = dwm.ball.valid;
    s.ball = dwm.ball.position;
    const auto sites = agent_.sites();
    for (const AsymmetricSite& site : sites) {
      const SiteFoci foci = site_foci(site);
      const double heading = site.dir.squared_norm() > 0.0 ? site.dir.angle() : 0.0;
      s.opponents.push_back({site.at, heading, foci.first, foci.second, 1.0});
    }
    const auto nodes = agent_.nodes();
    s.nodes.assign(nodes.begin(), nodes.end());
    const ModeTraits traits = traits_of(agent_.config().mode);
    if (traits.generator == PositionGenerator::point_voronoi) {
      const PointVoronoi& pvd = agent_.point_voronoi_diagram();
      for (const auto& e : pvd.edges) s.edges.push_back({pvd.nodes[e[0]], pvd.nodes[e[1]]});
      for (const auto& e : pvd.delaunay_edges) {
        if (e[0] < sites.size() && e[1] < sites.size()) {
          s.delaunay_edges.push_back({sites[e[0]].at, sites[e[1]].at});
        }
      }
    } else if (traits.generator == PositionGenerator::elvd) {
      const Elvd& elvd = agent_.elvd_diagram();
      for (const BisectorPolyline& pl : elvd.bisector_polylines) s.edges.push_back(pl.points);
      if (elvd.bisector_polylines.empty()) {
        for (const ElvdEdge& e : elvd.edges) {
          s.edges.push_back({elvd.nodes[e.nodes[0]], elvd.nodes[e.nodes[1]]});
        }
      }
    }
    s.title = "robot " + std::to_string(self) + " (" +
              std::string(tacit::to_string(agent_.config().mode)) +
              ") at t = " + std::to_string(static_cast<int>(dwm.time)) + " s";
    return s;
  }

  const TeamAgent& agent() const { return agent_; }

 private:
  TeamAgent agent_;
  AgentEndpoint endpoint_;
  PacketPath path_;
  AgentOutput output_;
};

}  // namespace

AgentFactory team_agent_factory(const AgentParams& params, BudgetSharing sharing) {
  return [params, sharing](const AgentConfig& config, std::uint64_t seed, Channel& channel) {
    AgentConfig c = config;
    c.budget_sharing = sharing;
    c.params = params;
    c.params.local.field = config.params.local.field;
    c.params.coordination.field = config.params.coordination.field;
    return std::unique_ptr<MatchAgent>(new TeamAgentAdapter(c, seed, channel));
  };
}

AgentFactory team_agent_factory() {
  return team_agent_factory(AgentParams{}, BudgetSharing::per_robot);
}

const TeamAgent* as_team_agent(const MatchAgent& agent) {
  const auto* a = dynamic_cast<const TeamAgentAdapter*>(&agent);
  return a ? &a->agent() : nullptr;
}

}  // namespace tacit::soccer
