#include "team_runtime.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tacit/core/roles.hpp"
#include "tacit/netem/shaper.hpp"
#include "tacit/soccer/behaviour.hpp"
#include "tacit/transport/inproc.hpp"

namespace tacit::soccer::detail {
namespace {

/// Player 1 keeps goal (SPL rule; CoordinationParams::goalie_robot, world.cpp's kick-off pose).
constexpr int kGoalieNumber = 1;

TimeNs to_ns(double seconds) {
  return static_cast<TimeNs>(std::llround(seconds * 1e9));
}

/// A pass-through channel that remembers the largest payload handed to it (the payload bound
/// the duel checks); everything else goes to the shaped channel unchanged.
class MeteredChannel final : public Channel {
 public:
  explicit MeteredChannel(Channel& inner) : inner_(inner) {}
  TransportStatus publish(std::span<const std::uint8_t> payload) override {
    max_bytes_ = std::max(max_bytes_, payload.size());
    return inner_.publish(payload);
  }
  TransportStatus publish_packet(const TeamPacket& packet) override {
    max_bytes_ = std::max(max_bytes_, packet.payload.size());
    return inner_.publish_packet(packet);
  }
  std::size_t take(std::vector<ReceivedPacket>& out, std::size_t max) override {
    return inner_.take(out, max);
  }
  bool wait(std::chrono::nanoseconds timeout) override { return inner_.wait(timeout); }
  int matched_peers() const override { return inner_.matched_peers(); }
  void close() override { inner_.close(); }
  ChannelCounters counters() const override { return inner_.counters(); }
  std::string backend_name() const override { return inner_.backend_name(); }
  std::size_t max_bytes() const { return max_bytes_; }

 private:
  Channel& inner_;
  std::size_t max_bytes_ = 0;
};

}  // namespace

TeamRuntime::TeamRuntime(const SoccerWorld& world, const TeamSetup& setup,
                         const AgentFactory& factory, std::uint64_t seed)
    : setup_(setup),
      n_(setup.side == Side::own ? world.params().own_players : world.params().opponent_players),
      bus_(std::make_unique<InprocBus>()),
      clock_(std::make_unique<ManualClock>(0)),
      ledger_(std::make_unique<TeamBudgetLedger>()),
      roles_(n_) {
  const SimParams& sp = world.params();
  const std::size_t un = static_cast<std::size_t>(n_);
  TransportConfig tc;
  tc.backend = "inproc";
  const TransportContext ctx{clock_.get(), bus_.get()};
  transport_ = make_inproc_transport(tc, ctx);
  ShaperProfile profile = setup.shaper ? *setup.shaper : ShaperProfile{};
  if (setup.unlimited_budget || !traits_of(setup.mode).budgeted()) profile.budget.enabled = false;
  // One budget value: the agents' BudgetManager and the shaper's ledger both read the budget.
  if (profile.budget.enabled) profile.budget.packets = static_cast<std::uint64_t>(setup.budget);
  perception_.reserve(un);
  const std::uint64_t off = setup.stream_offset;
  for (int r = 1; r <= n_; ++r) {
    ChannelConfig cc;
    cc.topic = "tacit_team";
    cc.team = setup.team;
    cc.sender = static_cast<std::uint16_t>(r);
    channels_.push_back(open_shaped_channel(*transport_, cc, profile, *clock_,
                                            derive_seed(seed, off + 100 + r), ledger_.get()));
    meters_.push_back(std::make_unique<MeteredChannel>(*channels_.back()));
    AgentConfig agent;
    agent.robot = r;
    agent.team_size = n_;
    agent.team = setup.team;
    agent.mode = setup.mode;
    agent.match_duration = sp.match_playing_seconds();
    agent.team_budget = setup.budget;
    agent.initial_pose = world.to_team_frame(setup.side, world.robot(setup.side, r).pose);
    agent.params.local.field = sp.field;
    agent.params.coordination.field = sp.field;
    agents_.push_back(factory(agent, derive_seed(seed, off + 200 + r), *meters_.back()));
    if (!agents_.back()) throw std::invalid_argument("run_match: the factory returned no agent");
    perception_.emplace_back(sp, r, derive_seed(seed, off + 300 + r), setup.side);
  }
  commands_.resize(un);
  decisions_.assign(un, nullptr);
  head_target_.resize(un);
  assignments_.assign(un * un, kNoRole);
  roles_.reserve(static_cast<std::size_t>(
      (sp.match_playing_seconds() + sp.game.halves * (sp.game.ready_max_s + sp.game.set_s) + 60) /
      sp.dt()));
}

TeamRuntime::~TeamRuntime() {
  agents_.clear();  // the agents' packet paths use the channels
  meters_.clear();
  channels_.clear();
}

void TeamRuntime::receive(double now) {
  clock_->set(to_ns(now));
  for (auto& ch : channels_) ch->pump();
  for (auto& a : agents_) a->receive(now);
}

void TeamRuntime::begin_step(double now, GameState state, bool cognition) {
  used_ = static_cast<int>(std::min<std::uint64_t>(ledger_->used(), 1u << 30));
  cognition_ = cognition;
  now_ = now;
  state_ = state;
}

void TeamRuntime::step(const SoccerWorld& world, std::size_t i) {
  const SimParams& sp = world.params();
  const Side side = setup_.side;
  const int number = static_cast<int>(i) + 1;
  const PerceptionFrame& frame = perception_[i].observe(world, head_target_[i]);
  decisions_[i] = cognition_ ? &agents_[i]->tick(now_, frame, state_, used_)
                             : &agents_[i]->perceive(now_, frame, state_, used_);
  const AgentBelief b = agents_[i]->belief();
  BehaviourInput in;
  in.role = decisions_[i]->role;
  in.target = decisions_[i]->target;
  in.believed_pose = b.pose;
  in.ball_valid = b.ball_valid;
  in.believed_ball = b.ball;
  in.believed_ball_velocity = b.ball_velocity;
  in.obstacles = b.obstacles;
  in.team = b.team;
  in.number = number;
  in.game_state = state_;
  in.kickoff_pose = world.to_team_frame(side, world.kickoff_pose(side, number));
  commands_[i] = own_behaviour(in, sp);
  if (commands_[i].kick) {
    commands_[i].kick_direction = world.to_team_frame(side, commands_[i].kick_direction);
  }
  head_target_[i].reset();
  if (b.ball_valid && distance(b.ball, b.pose.position) < sp.perception.head_track_ball_distance) {
    head_target_[i] = normalize_angle((b.ball - b.pose.position).angle() - b.pose.heading);
  }
}

void TeamRuntime::send(double now) {
  const std::uint64_t before = ledger_->used();
  for (auto& a : agents_) a->send(now);
  sent_ = ledger_->used() > before;
}

void TeamRuntime::record(const SoccerWorld& world, GameState state, double dt) {
  const std::size_t un = agents_.size();
  int nearest = 0;  // the active field player truly nearest to the ball (the goalie excluded)
  double nearest_d2 = 0.0;
  std::optional<std::uint64_t> first_digest;
  std::optional<bool> inputs_agree;
  for (std::size_t i = 0; i < un; ++i) {
    const int number = static_cast<int>(i) + 1;
    const RobotBody& body = world.robot(setup_.side, number);
    const RoleId role = decisions_[i]->role;
    tick_roles_[i] = role_from_id(role) ? role : kNoRole;
    on_field_[i] = body.on_field();
    active_[i] = body.on_field() && body.status != BodyStatus::fallen;
    if (active_[i] && number != kGoalieNumber) {
      const double d2 = (body.pose.position - world.ball().position).squared_norm();
      if (nearest == 0 || d2 < nearest_d2) nearest = number, nearest_d2 = d2;
    }
    if (const std::optional<std::uint64_t> d = agents_[i]->inputs_digest(); d && active_[i]) {
      if (!first_digest) {
        first_digest = d;
        inputs_agree = true;
      } else if (*d != *first_digest) {
        inputs_agree = false;
      }
    }
    for (std::size_t j = 0; j < un; ++j) assignments_[i * un + j] = kNoRole;
    for (const auto& [robot, r] : decisions_[i]->team_roles) {
      if (robot >= 1 && robot <= n_ && role_from_id(r)) {
        assignments_[i * un + static_cast<std::size_t>(robot - 1)] = r;
      }
    }
  }
  roles_.add_tick(dt, state == GameState::playing, std::span(tick_roles_.data(), un),
                  std::span<const bool>(on_field_.data(), un),
                  std::span<const bool>(active_.data(), un), assignments_, nearest, inputs_agree,
                  sent_ ? 1 : 0);
  sent_ = false;
}

TeamPackets TeamRuntime::packets() const {
  TeamPackets p;
  p.sent = ledger_->used();
  for (const std::unique_ptr<MatchAgent>& a : agents_) {
    const PacketPathCounters* c = a->packet_counters();
    if (!c) continue;
    p.delivered += c->events_decoded;
    for (const auto& [cause, k] : c->rejects) p.decode_failures += k;
    p.encode_failures += c->encode_errors;
    for (const auto& [status, k] : c->publish_refused) p.refused += k;
    p.refused += c->sends_held_for_discovery + c->encode_errors;
  }
  for (const auto& m : meters_) {
    p.max_payload_bytes =
        std::max(p.max_payload_bytes, static_cast<const MeteredChannel&>(*m).max_bytes());
  }
  return p;
}

}  // namespace tacit::soccer::detail
