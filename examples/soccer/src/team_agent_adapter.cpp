#include "tacit/soccer/team_agent_adapter.hpp"

#include <stdexcept>

#include "tacit/core/roles.hpp"
#include "tacit/core/team_agent.hpp"

namespace tacit::soccer {
namespace {

CoordinationMode parse_mode(const std::string& mode) {
  const std::optional<CoordinationMode> m = mode_from_string(mode);
  if (!m) throw std::invalid_argument("unknown coordination mode '" + mode + "'");
  return *m;
}

std::string role_label(RoleId id) {
  const auto r = role_from_id(id);
  return r ? std::string(tacit::to_string(*r)) : std::string("-");
}

class TeamAgentAdapter final : public MatchAgent {
 public:
  TeamAgentAdapter(const AgentConfig& config, std::uint64_t seed) : agent_(config, seed) {}

  void on_event(const TeamEvent& event, double /*now*/) override { agent_.on_event(event); }

  const AgentDecision& tick(double now, const PerceptionFrame& frame, GameState state,
                            int team_packets_used) override {
    AgentOutput out = agent_.tick(now, frame, state, team_packets_used);
    decision_.role = out.role;
    decision_.target = out.target;
    decision_.event_to_send = std::move(out.event_to_send);
    decision_.team_roles = std::move(out.team_roles);
    return decision_;
  }

  const AgentDecision& perceive(double /*now*/, const PerceptionFrame& frame, GameState /*state*/,
                                int /*team_packets_used*/) override {
    agent_.perceive(frame);
    decision_.event_to_send.reset();  // role, target and team roles: as the last tick left them
    return decision_;
  }

  void on_event_sent(const TeamEvent& event, bool accepted, double now) override {
    agent_.on_event_sent(event, accepted, now);
  }

  AgentBelief belief() const override {
    const LocalModel& lm = agent_.local_model();
    AgentBelief b;
    b.pose = lm.self.pose;
    if (lm.ball.valid) {
      b.ball_valid = true;
      b.ball = lm.ball.position;
    } else if (agent_.world().ball.valid) {  // the team ball when the own one is lost
      b.ball_valid = true;
      b.ball = agent_.world().ball.position;
    }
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
  AgentDecision decision_;
};

}  // namespace

AgentFactory team_agent_factory(const AgentParams& params, BudgetSharing sharing) {
  return [params, sharing](const AgentSetup& setup, std::uint64_t seed) {
    AgentConfig c;
    c.robot = setup.robot;
    c.team = setup.team;
    c.team_size = setup.team_size;
    c.mode = parse_mode(setup.mode);
    c.match_duration = setup.match_duration;
    c.team_budget = setup.team_budget;
    c.budget_sharing = sharing;
    c.initial_pose = setup.initial_pose;
    c.params = params;
    c.params.local.field = setup.field;
    c.params.coordination.field = setup.field;
    return std::unique_ptr<MatchAgent>(new TeamAgentAdapter(c, seed));
  };
}

AgentFactory team_agent_factory() {
  return team_agent_factory(AgentParams{}, BudgetSharing::per_robot);
}

AgentFactory team_agent_factory_for_pictures() {
  AgentParams params;
  params.trace_bisectors = true;
  return team_agent_factory(params, BudgetSharing::per_robot);
}

bool mode_has_unlimited_budget(const std::string& mode) {
  return traits_of(parse_mode(mode)).every_tick;
}

const TeamAgent* as_team_agent(const MatchAgent& agent) {
  const auto* a = dynamic_cast<const TeamAgentAdapter*>(&agent);
  return a ? &a->agent() : nullptr;
}

}  // namespace tacit::soccer
