#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <vector>

#include "netem_test_util.hpp"
#include "tacit/netem/loss_model.hpp"

using namespace tacit;
using namespace tacit::test;

namespace {

/// Robot 1 publishes `n` packets (1 ms apart); returns, per receiver 2..robots, whether each
/// sequence number arrived.
std::vector<std::vector<bool>> run_loss(const ShaperProfile& profile, std::size_t n,
                                        std::size_t robots = 2, std::uint64_t seed = 42) {
  ShapedTeam team(robots, profile, seed);
  std::vector<std::vector<bool>> arrived(robots - 1, std::vector<bool>(n, false));
  const auto payload = payload_of(0, 8);
  for (std::size_t i = 0; i < n; ++i) {
    team.clock.advance(kMs);
    REQUIRE(team.robot(1).publish(payload) == TransportStatus::ok);
    if (i % 512 == 511 || i + 1 == n) {
      for (std::size_t r = 2; r <= robots; ++r) {
        for (const auto& rp : team.take(r)) {
          REQUIRE(rp.packet.sequence < n);
          arrived[r - 2][rp.packet.sequence] = true;
        }
      }
    }
  }
  return arrived;
}

double loss_rate(const std::vector<bool>& arrived) {
  std::size_t lost = 0;
  for (bool a : arrived) lost += a ? 0 : 1;
  return static_cast<double>(lost) / static_cast<double>(arrived.size());
}

/// Lengths of the maximal runs of lost packets.
std::vector<std::size_t> loss_bursts(const std::vector<bool>& arrived) {
  std::vector<std::size_t> bursts;
  std::size_t run = 0;
  for (bool a : arrived) {
    if (!a) {
      ++run;
    } else if (run > 0) {
      bursts.push_back(run);
      run = 0;
    }
  }
  if (run > 0) bursts.push_back(run);
  return bursts;
}

ShaperProfile with_loss(const LossParams& loss) {
  ShaperProfile p = unlimited_profile();
  p.impairments.loss = loss;
  return p;
}

}  // namespace

TEST_CASE("Bernoulli loss is within 1 % (absolute) of the configured rate on 100k packets") {
  for (double prob : {0.05, 0.2, 0.4}) {
    LossParams loss;
    loss.model = LossModel::bernoulli;
    loss.probability = prob;
    const auto arrived = run_loss(with_loss(loss), 100'000);
    INFO("p = " << prob);
    CHECK(loss_rate(arrived[0]) == Approx(prob).margin(0.01));
  }
}

TEST_CASE("Gilbert-Elliott follows netem: loss decided by the state before the transition") {
  // p = r = 1, bad always loses (1-h = 1), good never (1-k = 0): the chain alternates
  // good, bad, good, ... and netem decides each packet's fate in the state it starts in, so
  // the pattern is received, lost, received, lost ...
  LossParams loss;
  loss.model = LossModel::gilbert_elliott;
  loss.gilbert_elliott = {1.0, 1.0, 1.0, 0.0};
  LossChain chain;
  Rng rng(1);
  for (int i = 0; i < 20; ++i) CHECK(draw_loss(loss, chain, rng) == (i % 2 == 1));
  // Through the channel: exactly every second packet arrives.
  const auto arrived = run_loss(with_loss(loss), 1000);
  for (std::size_t i = 0; i < 1000; ++i) CHECK(arrived[0][i] == (i % 2 == 0));
}

TEST_CASE("Gilbert-Elliott mean burst length is within 5 % of 1/r with h = 0") {
  LossParams loss;
  loss.model = LossModel::gilbert_elliott;
  loss.gilbert_elliott.p = 0.05;
  loss.gilbert_elliott.r = 0.25;
  loss.gilbert_elliott.one_minus_h = 1.0;  // h = 0: the bad state always loses
  loss.gilbert_elliott.one_minus_k = 0.0;  // the good state never loses
  const auto arrived = run_loss(with_loss(loss), 200'000);
  const auto bursts = loss_bursts(arrived[0]);
  REQUIRE(bursts.size() > 1000);
  double total = 0;
  for (auto b : bursts) total += static_cast<double>(b);
  const double mean_burst = total / static_cast<double>(bursts.size());
  CHECK(mean_burst == Approx(1.0 / 0.25).epsilon(0.05));
  // Stationary fraction of bad = p / (p + r).
  CHECK(loss_rate(arrived[0]) == Approx(0.05 / 0.30).epsilon(0.05));
}

TEST_CASE("4-state model follows netem's state meanings") {
  LossChain chain;
  Rng rng(5);
  LossParams loss;
  loss.model = LossModel::four_state;
  // 1 -> 3 (lost in burst) always, 3 -> 1 always: lost, received, lost, ...
  loss.four_state = {1.0, 1.0, 0.0, 1.0, 0.0};
  for (int i = 0; i < 10; ++i) CHECK(draw_loss(loss, chain, rng) == (i % 2 == 0));
  // 1 -> 4 (isolated loss) always; 4 -> 1 without a loss.
  chain = {};
  loss.four_state = {0.0, 1.0, 0.0, 1.0, 1.0};
  for (int i = 0; i < 10; ++i) {
    CHECK(draw_loss(loss, chain, rng) == (i % 2 == 0));
    CHECK(chain.state == (i % 2 == 0 ? 4 : 1));
  }
  // 1 -> 3, then 3 -> 2 (received in burst), 2 -> 3 (lost) ...: lost, received, lost, ...
  chain = {};
  loss.four_state = {1.0, 0.0, 1.0, 1.0, 0.0};
  const std::uint8_t states[] = {3, 2, 3, 2, 3};
  for (int i = 0; i < 5; ++i) {
    CHECK(draw_loss(loss, chain, rng) == (states[i] == 3));
    CHECK(chain.state == states[i]);
  }
  // Changing the model resets the chain to state 1.
  LossParams ge;
  ge.model = LossModel::gilbert_elliott;
  draw_loss(ge, chain, rng);
  CHECK(chain.model == LossModel::gilbert_elliott);
}

TEST_CASE("4-state loss rate is within 1 % of the analytic stationary value") {
  FourStateParams fs{0.03, 0.35, 0.15, 0.25, 0.02};
  // Transition matrix P(i -> j), states 1..4 as indices 0..3.
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 3) = fs.p14;
  P(0, 2) = fs.p13;
  P(0, 0) = 1 - fs.p13 - fs.p14;
  P(1, 2) = fs.p23;
  P(1, 1) = 1 - fs.p23;
  P(2, 1) = fs.p32;
  P(2, 0) = fs.p31;
  P(2, 2) = 1 - fs.p31 - fs.p32;
  P(3, 0) = 1;
  // Stationary π: π P = π, Σπ = 1.
  Eigen::Matrix4d A = P.transpose() - Eigen::Matrix4d::Identity();
  A.row(3).setOnes();
  Eigen::Vector4d b(0, 0, 0, 1);
  const Eigen::Vector4d pi = A.colPivHouseholderQr().solve(b);
  const double analytic = pi(2) + pi(3);  // lost iff the new state is 3 or 4
  REQUIRE(analytic > 0.05);

  LossParams loss;
  loss.model = LossModel::four_state;
  loss.four_state = fs;
  const auto arrived = run_loss(with_loss(loss), 400'000);
  CHECK(loss_rate(arrived[0]) == Approx(analytic).epsilon(0.01));
}

TEST_CASE("receiver-side loss draws per receiver / sender-side once for everyone") {
  LossParams loss;
  loss.model = LossModel::bernoulli;
  loss.probability = 0.3;
  SECTION("receiver side: independent patterns, each at the configured rate") {
    loss.side = LossSide::receiver;
    const auto arrived = run_loss(with_loss(loss), 100'000, 4);
    std::size_t both_lost = 0;
    for (std::size_t i = 0; i < arrived[0].size(); ++i)
      both_lost += (!arrived[0][i] && !arrived[1][i]) ? 1 : 0;
    for (const auto& a : arrived) CHECK(loss_rate(a) == Approx(0.3).margin(0.01));
    CHECK(arrived[0] != arrived[1]);
    // Independent: P(both lost) = 0.09.
    CHECK(static_cast<double>(both_lost) / 100'000.0 == Approx(0.09).margin(0.01));
  }
  SECTION("sender side: identical patterns at every receiver") {
    loss.side = LossSide::sender;
    const auto arrived = run_loss(with_loss(loss), 100'000, 4);
    CHECK(loss_rate(arrived[0]) == Approx(0.3).margin(0.01));
    CHECK(arrived[0] == arrived[1]);
    CHECK(arrived[0] == arrived[2]);
  }
}

TEST_CASE("loss counters say which side lost the packet") {
  LossParams loss;
  loss.model = LossModel::bernoulli;
  loss.probability = 1.0;
  for (LossSide side : {LossSide::receiver, LossSide::sender}) {
    loss.side = side;
    ShapedTeam team(2, with_loss(loss));
    for (int i = 0; i < 10; ++i)
      REQUIRE(team.robot(1).publish(payload_of(i)) == TransportStatus::ok);
    CHECK(team.take(2).empty());
    const ShaperCounters tx = team.robot(1).shaper_counters();
    const ShaperCounters rx = team.robot(2).shaper_counters();
    CHECK(tx.sent == 10);
    if (side == LossSide::sender) {
      CHECK(tx.lost_on_send == 10);
      CHECK(tx.handed_to_inner == 0);
      CHECK(rx.received == 0);
    } else {
      CHECK(tx.lost_on_send == 0);
      CHECK(tx.handed_to_inner == 10);
      CHECK(rx.received == 10);
      CHECK(rx.lost_on_receive == 10);
    }
    CHECK(rx.delivered == 0);
  }
}
