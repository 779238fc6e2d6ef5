#pragma once
// The daemon's team link: the transport (one DDS participant) and the team channel wrapped in
// the netem shaper (and the team key's authentication), with the robot's view of the team budget.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tacit/daemon/budget_view.hpp"
#include "tacit/daemon/config.hpp"
#include "tacit/netem/budget_ledger.hpp"
#include "tacit/transport/channel.hpp"
#include "tacit/transport/transport.hpp"

namespace tacit {

class ShapedLink final : public BudgetView {
 public:
  /// Creates the transport named by config.transport (or the inproc backend when
  /// context.inproc_bus is set: tests) and opens config.topic with team and robot id, shaped by
  /// config.shaper_profile and seeded with config.effective_seed(). context.clock is required.
  /// Throws TransportError (the vendor or the backend refused) or std::runtime_error (profile).
  ShapedLink(const DaemonConfig& config, const TransportContext& context);
  ~ShapedLink() override;
  ShapedLink(const ShapedLink&) = delete;
  ShapedLink& operator=(const ShapedLink&) = delete;

  /// The team channel: shaped, and signed/checked when config.team_key is set
  /// (AuthenticatedChannel over the ShapedChannel).
  Channel& channel();
  /// Largest event payload the channel takes (128, or 112 with authentication).
  std::size_t max_payload() const;
  /// The authentication's counters by name; empty without a key.
  std::vector<std::pair<std::string, std::uint64_t>> auth_counters() const;
  /// The transport (its DDS participant) the channel is on: the local topics open here too.
  Transport& transport();
  /// The team's packets as this robot knows them: its sends (counted by the shaper) and the
  /// valid teammate packets its packet path heard (noted in ledger()).
  std::uint64_t used() const override;
  /// The ledger behind used(): give it to the packet path (PacketPath's heard_ledger).
  TeamBudgetLedger& ledger();
  /// What is left of the profile's budget (huge when the budget is disabled).
  std::uint64_t remaining() const override;
  /// Live reload (SIGHUP); the profile's budget.packets is replaced by the config's team_budget,
  /// as at start. Throws std::runtime_error (ShaperProfileError) and keeps the old profile when
  /// `profile` is invalid.
  void set_profile(const ShaperProfile& profile);
  /// The shaper's counters by name (counters_as_list).
  std::vector<std::pair<std::string, std::uint64_t>> shaper_counters() const;
  /// Closes the channel (idempotent).
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tacit
