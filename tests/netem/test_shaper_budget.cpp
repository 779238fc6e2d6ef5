#include <catch2/catch.hpp>

#include <vector>

#include "netem_test_util.hpp"

using namespace tacit;
using namespace tacit::test;

namespace {

ShaperProfile budget_profile(std::uint64_t packets) {
  ShaperProfile p;
  p.budget.enabled = true;
  p.budget.packets = packets;
  return p;
}

/// A channel whose publish always fails: checks that refused sends are refunded.
class FailingChannel final : public Channel {
 public:
  TransportStatus publish(std::span<const std::uint8_t>) override {
    return TransportStatus::backend_error;
  }
  TransportStatus publish_packet(const TeamPacket&) override {
    return TransportStatus::backend_error;
  }
  std::size_t take(std::vector<ReceivedPacket>&, std::size_t) override { return 0; }
  bool wait(std::chrono::nanoseconds) override { return false; }
  int matched_peers() const override { return 0; }
  void close() override {}
  ChannelCounters counters() const override { return {}; }
  std::string backend_name() const override { return "failing"; }
};

}  // namespace

TEST_CASE("without a ledger each robot's shaper counts its own sends only") {
  ShapedTeam team(3, budget_profile(10));
  for (int i = 0; i < 3; ++i) REQUIRE(team.robot(1).publish(payload_of(i)) == TransportStatus::ok);
  for (int i = 0; i < 2; ++i) REQUIRE(team.robot(2).publish(payload_of(i)) == TransportStatus::ok);
  team.pump_all();
  // Hearing a packet is not counting it: the packet path notes it once it has checked it.
  CHECK(team.robot(1).budget_used() == 3);
  CHECK(team.robot(2).budget_used() == 2);
  CHECK(team.robot(3).budget_used() == 0);
  CHECK(team.robot(3).budget_remaining() == 10);
  CHECK(team.robot(1).budget_limit() == 10);

  // Robot 1 uses up its view of the rest; its next send is refused and counted, not dropped.
  for (int i = 0; i < 7; ++i) REQUIRE(team.robot(1).publish(payload_of(i)) == TransportStatus::ok);
  CHECK(team.robot(1).publish(payload_of(9)) == TransportStatus::over_budget);
  CHECK(team.robot(1).budget_remaining() == 0);
  const ShaperCounters c1 = team.robot(1).shaper_counters();
  CHECK(c1.refused_over_budget == 1);
  CHECK(c1.sent == 10);
  CHECK(team.robot(1).counters().publish_failed == 1);
  CHECK(team.robot(1).counters().published == 10);
  team.pump_all();
  CHECK(team.take(3).size() == 12);  // 10 from robot 1 + 2 from robot 2; the refused one: none
}

TEST_CASE("a robot's ledger counts its sends and the teammate packets noted as heard") {
  ManualClock clock;
  InprocBus bus;
  TransportConfig cfg;
  cfg.backend = "inproc";
  auto transport = make_transport(cfg, {&clock, &bus});
  ChannelConfig one, two;
  one.team = two.team = 1;
  one.sender = 1;
  two.sender = 2;
  TeamBudgetLedger view;  // robot 1's view, as tacitd's ShapedLink keeps it
  auto a = open_shaped_channel(*transport, one, budget_profile(5), clock, 1, &view);
  auto b = open_shaped_channel(*transport, two, budget_profile(5), clock, 1);
  for (int i = 0; i < 3; ++i) REQUIRE(b->publish(payload_of(i)) == TransportStatus::ok);
  std::vector<ReceivedPacket> got;
  CHECK(a->take(got) == 3);
  CHECK(a->budget_used() == 0);  // delivered, not yet checked by the packet path
  for (std::size_t i = 0; i < got.size(); ++i) view.note_heard();
  CHECK(a->budget_used() == 3);
  CHECK(view.heard() == 3);
  REQUIRE(a->publish(payload_of(7)) == TransportStatus::ok);
  REQUIRE(a->publish(payload_of(8)) == TransportStatus::ok);
  CHECK(a->publish(payload_of(9)) == TransportStatus::over_budget);
  CHECK(a->budget_used() == 5);
  // A refund takes back a send, never a heard packet.
  CHECK(view.refund());
  CHECK(view.refund());
  CHECK_FALSE(view.refund());
  CHECK(view.used() == 3);
}

TEST_CASE("lost packets still count because the radio sent them but nobody heard them") {
  ShaperProfile p = budget_profile(100);
  p.impairments.loss.model = LossModel::bernoulli;
  p.impairments.loss.probability = 1.0;
  ShapedTeam team(2, p);
  for (int i = 0; i < 4; ++i) REQUIRE(team.robot(1).publish(payload_of(i)) == TransportStatus::ok);
  team.pump_all();
  CHECK(team.robot(1).budget_used() == 4);
  CHECK(team.robot(2).budget_used() == 0);  // nothing heard: robot 2's view lags the truth
}

TEST_CASE("a shared ledger is the authority: every send of every robot counts once") {
  TeamBudgetLedger ledger;
  ShaperProfile p = budget_profile(1200);
  p.impairments.loss.model = LossModel::bernoulli;  // heavy loss must not matter to the ledger
  p.impairments.loss.probability = 0.5;
  ShapedTeam team(7, p, 42, &ledger);
  std::uint64_t ok = 0, refused = 0;
  for (int round = 0; round < 250; ++round) {
    for (std::size_t r = 1; r <= 7; ++r) {
      const auto st = team.robot(r).publish(payload_of(round));
      if (st == TransportStatus::ok)
        ++ok;
      else if (st == TransportStatus::over_budget)
        ++refused;
      else
        FAIL("unexpected status " << to_string(st));
    }
    team.pump_all();
  }
  CHECK(ok == 1200);
  CHECK(refused == 250 * 7 - 1200);
  CHECK(ledger.used() == 1200);
  CHECK(ledger.refused() == refused);
  for (std::size_t r = 1; r <= 7; ++r) {
    CHECK(team.robot(r).budget_used() == 1200);
    CHECK(team.robot(r).budget_remaining() == 0);
  }
}

TEST_CASE("budget disabled means unlimited sends that are still counted in the ledger") {
  TeamBudgetLedger ledger;
  ShapedTeam team(2, unlimited_profile(), 42, &ledger);
  for (int i = 0; i < 5000; ++i)
    REQUIRE(team.robot(1).publish(payload_of(i)) == TransportStatus::ok);
  CHECK(team.robot(1).budget_remaining() == TeamBudgetLedger::kUnlimited);
  CHECK(team.robot(1).budget_limit() == TeamBudgetLedger::kUnlimited);
  CHECK(ledger.used() == 5000);
  CHECK(team.take(2).size() == 5000);
}

TEST_CASE("set_profile keeps the budget counts") {
  ShapedTeam team(2, budget_profile(3));
  for (int i = 0; i < 3; ++i) REQUIRE(team.robot(1).publish(payload_of(i)) == TransportStatus::ok);
  CHECK(team.robot(1).publish(payload_of(3)) == TransportStatus::over_budget);
  ShaperProfile more = budget_profile(5);
  more.impairments.loss.model = LossModel::bernoulli;
  more.impairments.loss.probability = 0.0;
  team.robot(1).set_profile(more);
  CHECK(team.robot(1).budget_used() == 3);
  CHECK(team.robot(1).budget_remaining() == 2);
  CHECK(team.robot(1).publish(payload_of(4)) == TransportStatus::ok);
  CHECK(team.robot(1).publish(payload_of(5)) == TransportStatus::ok);
  CHECK(team.robot(1).publish(payload_of(6)) == TransportStatus::over_budget);
  // An invalid profile is refused and the old one stays.
  ShaperProfile bad = more;
  bad.impairments.duplicate_probability = 2.0;
  CHECK_THROWS_AS(team.robot(1).set_profile(bad), ShaperProfileError);
  CHECK(team.robot(1).profile().budget.packets == 5);
}

TEST_CASE("a send the inner channel refuses is refunded / not counted") {
  ManualClock clock;
  TeamBudgetLedger ledger;
  ShapedChannelOptions options;
  options.team = 1;
  options.sender = 1;
  options.ledger = &ledger;
  auto ch = make_shaped_channel(std::make_unique<FailingChannel>(), budget_profile(10), clock, 1,
                                options);
  CHECK(ch->publish(payload_of(0)) == TransportStatus::backend_error);
  CHECK(ledger.used() == 0);
  CHECK(ch->shaper_counters().inner_failed == 1);
  CHECK(ch->shaper_counters().sent == 0);
  CHECK(ch->counters().publish_failed == 1);
  CHECK(ch->backend_name() == "netem(failing)");
}

TEST_CASE("ledger arithmetic") {
  TeamBudgetLedger ledger;
  CHECK_FALSE(ledger.refund());
  CHECK(ledger.try_consume(2));
  CHECK(ledger.try_consume(2));
  CHECK_FALSE(ledger.try_consume(2));
  CHECK(ledger.used() == 2);
  CHECK(ledger.remaining(2) == 0);
  CHECK(ledger.remaining(5) == 3);
  CHECK(ledger.remaining(TeamBudgetLedger::kUnlimited) == TeamBudgetLedger::kUnlimited);
  CHECK(ledger.refund());
  CHECK(ledger.used() == 1);
  CHECK(ledger.refused() == 1);
}
