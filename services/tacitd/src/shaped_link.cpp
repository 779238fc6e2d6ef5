#include "tacit/daemon/shaped_link.hpp"

#include "tacit/netem/shaper.hpp"
#include "tacit/transport/authenticated_channel.hpp"
#include "tacit/transport/team_key.hpp"

namespace tacit {

namespace {

/// The profile with the team budget of the daemon's config: one budget value, read by the
/// agent's BudgetManager and by the shaper's budget stage alike.
ShaperProfile with_team_budget(ShaperProfile profile, int team_budget) {
  if (profile.budget.enabled) profile.budget.packets = static_cast<std::uint64_t>(team_budget);
  return profile;
}

}  // namespace

struct ShapedLink::Impl {
  SystemClock counter_clock;  ///< the authentication's send counters (must outlive `outer`)
  TeamBudgetLedger ledger;    ///< own sends (the shaper) + valid teammate packets (packet path)
  int team_budget = 0;
  std::unique_ptr<Transport> transport;
  ShapedChannel* channel = nullptr;      ///< the shaper, owned by `outer`
  std::unique_ptr<Channel> outer;        ///< the shaper, or the authentication over it
  AuthenticatedChannel* auth = nullptr;  ///< == outer when authenticated
};

ShapedLink::ShapedLink(const DaemonConfig& config, const TransportContext& context)
    : impl_(std::make_unique<Impl>()) {
  impl_->team_budget = config.team_budget;
  TransportConfig tc = to_transport_config(config);
  if (context.inproc_bus != nullptr) tc.backend = "inproc";
  impl_->transport = make_transport(tc, context);
  ChannelConfig cc;
  cc.topic = config.topic;
  cc.team = config.team;
  cc.sender = static_cast<std::uint16_t>(config.robot);
  const ShaperProfile profile = with_team_budget(
      config.shaper_profile ? *config.shaper_profile : ShaperProfile{}, config.team_budget);
  if (context.clock == nullptr) throw TransportError("ShapedLink: context.clock is required");
  std::unique_ptr<ShapedChannel> shaped = open_shaped_channel(
      *impl_->transport, cc, profile, *context.clock, config.effective_seed(), &impl_->ledger);
  impl_->channel = shaped.get();
  if (config.team_key) {
    AuthChannelOptions options;
    options.team = config.team;
    options.sender = static_cast<std::uint16_t>(config.robot);
    auto auth = std::make_unique<AuthenticatedChannel>(std::move(shaped), *config.team_key,
                                                       impl_->counter_clock, options);
    impl_->auth = auth.get();
    impl_->outer = std::move(auth);
  } else {
    impl_->outer = std::move(shaped);
  }
}

ShapedLink::~ShapedLink() {
  if (impl_) {
    impl_->outer.reset();
    impl_->transport.reset();
  }
}

Channel& ShapedLink::channel() {
  return *impl_->outer;
}
std::size_t ShapedLink::max_payload() const {
  return impl_->auth ? kMaxAuthenticatedPayload : kMaxTeamPayload;
}
std::vector<std::pair<std::string, std::uint64_t>> ShapedLink::auth_counters() const {
  if (!impl_->auth) return {};
  return counters_as_list(impl_->auth->auth_counters());
}
Transport& ShapedLink::transport() {
  return *impl_->transport;
}
std::uint64_t ShapedLink::used() const {
  return impl_->channel->budget_used();
}
std::uint64_t ShapedLink::remaining() const {
  return impl_->channel->budget_remaining();
}
void ShapedLink::set_profile(const ShaperProfile& profile) {
  impl_->channel->set_profile(with_team_budget(profile, impl_->team_budget));
}
TeamBudgetLedger& ShapedLink::ledger() {
  return impl_->ledger;
}
std::vector<std::pair<std::string, std::uint64_t>> ShapedLink::shaper_counters() const {
  return counters_as_list(impl_->channel->shaper_counters());
}
void ShapedLink::close() {
  impl_->outer->close();
}

}  // namespace tacit
