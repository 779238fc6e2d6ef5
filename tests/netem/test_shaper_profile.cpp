#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "tacit/netem/shaper.hpp"

using namespace tacit;

namespace {

/// Parses and returns the error; fails the test if no error is thrown.
ShaperProfileError parse_error(const std::string& yaml) {
  try {
    parse_shaper_profile(yaml, "test.yaml");
  } catch (const ShaperProfileError& e) {
    return e;
  }
  FAIL("no ShaperProfileError for:\n" << yaml);
  throw std::logic_error("unreachable");
}

}  // namespace

TEST_CASE("shaper profile defaults are a clean SPL channel") {
  const ShaperProfile p;
  CHECK(p.budget.enabled);
  CHECK(p.budget.packets == 1200);
  CHECK(p.size.limit_bytes == 128);
  CHECK(p.size.oversize == OversizePolicy::refuse);
  CHECK(p.rate.bytes_per_second == 0);
  CHECK(p.impairments.loss.model == LossModel::none);
  CHECK(p.impairments.delay.constant_ns == 0);
  CHECK(p.impairments.delay.jitter_ns == 0);
  CHECK(p.impairments.duplicate_probability == 0.0);
  CHECK(p.impairments.corrupt_probability == 0.0);
  CHECK(p.impairments.partitions.empty());
  CHECK(p.phases.empty());
  CHECK_NOTHROW(validate_shaper_profile(p));
  // An empty document is the default profile.
  const ShaperProfile empty = parse_shaper_profile("", "empty");
  CHECK(empty.budget.packets == 1200);
  CHECK(empty.size.limit_bytes == 128);
}

TEST_CASE("shaper profile parses every section") {
  const std::string yaml = R"(
budget: {enabled: true, packets: 600}
size: {limit_bytes: 100, oversize: truncate}
rate: {bytes_per_second: 12800, overhead_bytes: 60}
queue_limit: 50
loss: {model: gilbert_elliott, side: sender, p: 0.1, r: 0.4, one_minus_h: 0.9, one_minus_k: 0.01}
delay: {constant_ms: 2.5, jitter_ms: 1, distribution: pareto, pareto_shape: 4, reorder: false}
duplicate: 0.01
corrupt: 0.02
partitions:
  - {from: 1, to: 2}
  - {from: 3, to: 4, both_ways: true}
phases:
  - {start_s: 60, name: blackout, loss: {model: bernoulli, probability: 1.0}}
  - start_s: 90.5
    loss: {model: four_state, p13: 0.1, p23: 0.5}
    duplicate: 0
    partitions: []
)";
  const ShaperProfile p = parse_shaper_profile(yaml, "inline");
  CHECK(p.budget.packets == 600);
  CHECK(p.size.limit_bytes == 100);
  CHECK(p.size.oversize == OversizePolicy::truncate);
  CHECK(p.rate.bytes_per_second == 12800);
  CHECK(p.rate.overhead_bytes == 60);
  CHECK(p.queue_limit == 50);
  const LossParams& l = p.impairments.loss;
  CHECK(l.model == LossModel::gilbert_elliott);
  CHECK(l.side == LossSide::sender);
  CHECK(l.gilbert_elliott.p == 0.1);
  CHECK(l.gilbert_elliott.r == 0.4);
  CHECK(l.gilbert_elliott.one_minus_h == 0.9);
  CHECK(l.gilbert_elliott.one_minus_k == 0.01);
  const DelayParams& d = p.impairments.delay;
  CHECK(d.constant_ns == 2'500'000);
  CHECK(d.jitter_ns == 1'000'000);
  CHECK(d.distribution == DelayDistribution::pareto);
  CHECK(d.pareto_shape == 4.0);
  CHECK_FALSE(d.reorder);
  CHECK(p.impairments.duplicate_probability == 0.01);
  CHECK(p.impairments.corrupt_probability == 0.02);
  REQUIRE(p.impairments.partitions.size() == 3);
  CHECK(p.impairments.partitions[0] == PartitionLink{1, 2});
  CHECK(p.impairments.partitions[1] == PartitionLink{3, 4});
  CHECK(p.impairments.partitions[2] == PartitionLink{4, 3});
  REQUIRE(p.phases.size() == 2);
  CHECK(p.phases[0].start_ns == 60'000'000'000);
  CHECK(p.phases[0].name == "blackout");
  REQUIRE(p.phases[0].loss);
  CHECK(p.phases[0].loss->probability == 1.0);
  CHECK_FALSE(p.phases[0].delay);
  CHECK(p.phases[1].start_ns == 90'500'000'000);
  REQUIRE(p.phases[1].loss);
  const FourStateParams& fs = p.phases[1].loss->four_state;
  CHECK(fs.p13 == 0.1);
  CHECK(fs.p31 == Approx(0.9));  // netem's default p31 = 1 - p13
  CHECK(fs.p32 == 0.0);
  CHECK(fs.p23 == 0.5);
  CHECK(fs.p14 == 0.0);
  REQUIRE(p.phases[1].partitions);
  CHECK(p.phases[1].partitions->empty());
}

TEST_CASE("gemodel with only p takes netem's defaults r=1 / 1-h=1 / 1-k=0") {
  const ShaperProfile p = parse_shaper_profile("loss: {model: gilbert_elliott, p: 0.2}", "x");
  const auto& ge = p.impairments.loss.gilbert_elliott;
  CHECK(ge.p == 0.2);
  CHECK(ge.r == 1.0);
  CHECK(ge.one_minus_h == 1.0);
  CHECK(ge.one_minus_k == 0.0);
}

TEST_CASE("phases override the base only where set and start relative to the shaper") {
  const ShaperProfile p = parse_shaper_profile(R"(
loss: {model: bernoulli, probability: 0.1}
delay: {constant_ms: 5}
phases:
  - {start_s: 60, loss: {model: bernoulli, probability: 1}}
  - {start_s: 90, loss: {model: bernoulli, probability: 0.4}, delay: {constant_ms: 1}}
)",
                                               "x");
  using test_s = std::int64_t;
  auto at = [&](test_s s) { return impairments_at(p, s * 1'000'000'000); };
  CHECK(phase_index_at(p, -5) == -1);
  CHECK(phase_index_at(p, 0) == -1);
  CHECK(phase_index_at(p, 59'999'999'999) == -1);
  CHECK(phase_index_at(p, 60'000'000'000) == 0);
  CHECK(phase_index_at(p, 90'000'000'000) == 1);
  CHECK(at(10).loss.probability == 0.1);
  CHECK(at(70).loss.probability == 1.0);
  CHECK(at(70).delay.constant_ns == 5'000'000);  // not overridden: base value
  CHECK(at(100).loss.probability == 0.4);
  CHECK(at(100).delay.constant_ns == 1'000'000);
}

TEST_CASE("profile errors name file / line / key and reason") {
  SECTION("unknown top-level key") {
    const auto e = parse_error("budget: {packets: 10}\nlosss: {model: none}\n");
    CHECK(e.origin() == "test.yaml");
    CHECK(e.line() == 2);
    CHECK(e.key() == "losss");
    CHECK_THAT(e.reason(), Catch::Contains("unknown key"));
    CHECK_THAT(std::string(e.what()), Catch::StartsWith("test.yaml:2: key 'losss'"));
  }
  SECTION("unknown nested key") {
    const auto e = parse_error("delay:\n  constant_ms: 1\n  jiter_ms: 2\n");
    CHECK(e.line() == 3);
    CHECK(e.key() == "delay.jiter_ms");
  }
  SECTION("key of another loss model") {
    const auto e = parse_error("loss:\n  model: bernoulli\n  probability: 0.1\n  p13: 0.2\n");
    CHECK(e.line() == 4);
    CHECK(e.key() == "loss.p13");
    CHECK_THAT(e.reason(), Catch::Contains("bernoulli"));
  }
  SECTION("probability above 1") {
    const auto e = parse_error("loss: {model: bernoulli, probability: 5}\n");
    CHECK(e.line() == 1);
    CHECK(e.key() == "loss.probability");
    CHECK_THAT(e.reason(), Catch::Contains("[0, 1]"));
  }
  SECTION("negative probability") {
    CHECK(parse_error("duplicate: -0.1").key() == "duplicate");
  }
  SECTION("negative delay") {
    const auto e = parse_error("\ndelay: {constant_ms: -3}\n");
    CHECK(e.line() == 2);
    CHECK(e.key() == "delay.constant_ms");
    CHECK_THAT(e.reason(), Catch::Contains("negative"));
  }
  SECTION("wrong types") {
    CHECK(parse_error("budget: {packets: lots}").key() == "budget.packets");
    CHECK(parse_error("budget: {packets: 12.5}").key() == "budget.packets");
    CHECK(parse_error("budget: {enabled: maybe}").key() == "budget.enabled");
    CHECK(parse_error("delay: {jitter_ms: [1, 2]}").key() == "delay.jitter_ms");
    CHECK(parse_error("delay: 5").key() == "delay");
    CHECK(parse_error("partitions: {from: 1}").key() == "partitions");
    CHECK(parse_error("corrupt: .nan").key() == "corrupt");
    CHECK(parse_error("- just\n- a list\n").key().empty());
  }
  SECTION("bad enum values") {
    const auto e = parse_error("loss: {model: markov}");
    CHECK(e.key() == "loss.model");
    CHECK_THAT(e.reason(), Catch::Contains("gilbert_elliott"));
    CHECK(parse_error("delay: {distribution: cauchy}").key() == "delay.distribution");
    CHECK(parse_error("size: {oversize: drop}").key() == "size.oversize");
    CHECK(parse_error("loss: {model: bernoulli, probability: 0.1, side: both}").key() ==
          "loss.side");
  }
  SECTION("out of range integers") {
    CHECK(parse_error("size: {limit_bytes: 129}").key() == "size.limit_bytes");
    CHECK(parse_error("size: {limit_bytes: 0}").key() == "size.limit_bytes");
    CHECK(parse_error("queue_limit: 0").key() == "queue_limit");
    CHECK(parse_error("budget: {packets: -1}").key() == "budget.packets");
    CHECK(parse_error("rate: {overhead_bytes: -5}").key() == "rate.overhead_bytes");
  }
  SECTION("model parameters missing or inconsistent") {
    CHECK(parse_error("loss: {model: bernoulli}").key() == "loss.probability");
    CHECK(parse_error("loss: {model: gilbert_elliott}").key() == "loss.p");
    CHECK(parse_error("loss: {model: four_state, p13: 0.7, p14: 0.5}").key() == "loss.p14");
    CHECK(parse_error("loss: {model: four_state, p13: 0.1, p31: 0.7, p32: 0.5}").key() ==
          "loss.p32");
    CHECK(parse_error("delay: {jitter_ms: 1, distribution: pareto, pareto_shape: 2}").key() ==
          "delay.pareto_shape");
  }
  SECTION("phases") {
    const auto e = parse_error("phases:\n  - {start_s: 10}\n  - {start_s: 5}\n");
    CHECK(e.line() == 3);
    CHECK(e.key() == "phases[1].start_s");
    CHECK(parse_error("phases:\n  - {loss: {model: none}}\n").key() == "phases[0].start_s");
    CHECK(parse_error("phases:\n  - {start_s: 1, budget: {packets: 3}}\n").key() ==
          "phases[0].budget");
  }
  SECTION("partitions") {
    CHECK(parse_error("partitions:\n  - {from: 2, to: 2}\n").key() == "partitions[0]");
    CHECK(parse_error("partitions:\n  - {from: 2}\n").key() == "partitions[0].to");
    CHECK(parse_error("partitions:\n  - {from: 70000, to: 1}\n").key() == "partitions[0].from");
  }
  SECTION("duplicate key") {
    const auto e = parse_error("duplicate: 0.1\nduplicate: 0.2\n");
    CHECK(e.line() == 2);
    CHECK_THAT(e.reason(), Catch::Contains("duplicate key"));
  }
  SECTION("YAML syntax error") {
    const auto e = parse_error("loss: {model: bernoulli\n");
    CHECK(e.line() >= 1);
    CHECK_THAT(e.reason(), Catch::Contains("YAML syntax error"));
  }
}

TEST_CASE("profiles built in code are validated with the YAML key names") {
  auto error_key = [](const ShaperProfile& p) {
    try {
      validate_shaper_profile(p, "code");
    } catch (const ShaperProfileError& e) {
      CHECK(e.origin() == "code");
      CHECK(e.line() == 0);
      return e.key();
    }
    return std::string("<no error>");
  };
  ShaperProfile p;
  p.impairments.loss.probability = 1.5;
  CHECK(error_key(p) == "loss.probability");
  p = {};
  p.impairments.delay.jitter_ns = -1;
  CHECK(error_key(p) == "delay.jitter_ms");
  p = {};
  p.size.limit_bytes = 500;
  CHECK(error_key(p) == "size.limit_bytes");
  p = {};
  p.phases.resize(2);
  p.phases[0].start_ns = 5;
  p.phases[1].start_ns = 5;
  CHECK(error_key(p) == "phases[1].start_s");
  p = {};
  p.phases.resize(1);
  p.phases[0].corrupt_probability = -0.5;
  CHECK(error_key(p) == "phases[0].corrupt");
}

TEST_CASE("load_shaper_profile reports a missing file") {
  try {
    load_shaper_profile("/nonexistent/dir/profile.yaml");
    FAIL("no error");
  } catch (const ShaperProfileError& e) {
    CHECK(e.origin() == "/nonexistent/dir/profile.yaml");
    CHECK_THAT(e.reason(), Catch::Contains("cannot open"));
  }
}

TEST_CASE("every example profile in deploy/shaper loads") {
  namespace fs = std::filesystem;
  const fs::path dir(TACIT_SHAPER_PROFILE_DIR);
  REQUIRE(fs::is_directory(dir));
  std::size_t loaded = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    INFO(entry.path().string());
    CHECK_NOTHROW(load_shaper_profile(entry.path().string()));
    ++loaded;
  }
  CHECK(loaded >= 5);

  const ShaperProfile spl = load_shaper_profile((dir / "spl.yaml").string());
  CHECK(spl.budget.enabled);
  CHECK(spl.budget.packets == 1200);
  CHECK(spl.size.limit_bytes == 128);
  CHECK(spl.impairments.loss.model != LossModel::none);
  const ShaperProfile clean = load_shaper_profile((dir / "clean.yaml").string());
  CHECK(clean.impairments.loss.model == LossModel::none);
  CHECK(clean.budget.packets == 1200);
  const ShaperProfile perfect = load_shaper_profile((dir / "perfect.yaml").string());
  CHECK_FALSE(perfect.budget.enabled);
  const ShaperProfile lossy = load_shaper_profile((dir / "lossy40.yaml").string());
  CHECK(lossy.impairments.loss.model == LossModel::bernoulli);
  CHECK(lossy.impairments.loss.probability == 0.4);
  const ShaperProfile blackout = load_shaper_profile((dir / "blackout.yaml").string());
  REQUIRE(blackout.phases.size() >= 2);
  CHECK(impairments_at(blackout, 30 * 1'000'000'000LL).loss.model == LossModel::none);
  CHECK(impairments_at(blackout, 75 * 1'000'000'000LL).loss.probability == 1.0);
  CHECK(impairments_at(blackout, 120 * 1'000'000'000LL).loss.probability == 0.4);
}

TEST_CASE("enum names are stable") {
  CHECK(std::string(to_string(LossModel::none)) == "none");
  CHECK(std::string(to_string(LossModel::bernoulli)) == "bernoulli");
  CHECK(std::string(to_string(LossModel::gilbert_elliott)) == "gilbert_elliott");
  CHECK(std::string(to_string(LossModel::four_state)) == "four_state");
  CHECK(std::string(to_string(LossSide::receiver)) == "receiver");
  CHECK(std::string(to_string(LossSide::sender)) == "sender");
  CHECK(std::string(to_string(DelayDistribution::uniform)) == "uniform");
  CHECK(std::string(to_string(DelayDistribution::normal)) == "normal");
  CHECK(std::string(to_string(DelayDistribution::pareto)) == "pareto");
  CHECK(std::string(to_string(DelayDistribution::paretonormal)) == "paretonormal");
  CHECK(std::string(to_string(OversizePolicy::refuse)) == "refuse");
  CHECK(std::string(to_string(OversizePolicy::truncate)) == "truncate");
}
