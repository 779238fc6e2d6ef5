// tacit-bench auth: a tiny in-process run (no timing is asserted) and the report's shape.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "auth_bench.hpp"

using namespace tacit::bench;

TEST_CASE("auth bench run accepts every signed packet and rejects every forged one") {
  AuthBenchOptions o;
  o.packets = 20;
  o.blocks = 3;
  o.size = 100;
  const AuthBenchReport r = run_auth_bench(o);
  CHECK(r.accepted == 20 * 4);  // the unmeasured first block included
  CHECK(r.rejected_bad_mac == 20 * 4);
  CHECK(r.trailer_bytes == 16);
  CHECK(r.max_payload == 112);
  CHECK(r.auth_publish.count == 3);
  CHECK(r.sign_overhead.count == 3);
  CHECK(r.verify_overhead.count == 3);

  const auto j = report_json(r);
  CHECK(j["bench"] == "auth");
  CHECK(j["payload_bytes"] == 100);
  CHECK(j["trailer_share_of_128"] == 0.125);
  for (const char* k : {"plain_publish", "auth_publish", "plain_take", "auth_take", "forged_take",
                        "sign_overhead", "verify_overhead"}) {
    INFO(k);
    CHECK(j["per_packet"][k]["blocks"] == 3);
  }
  CHECK(j["ratios"].contains("auth_publish_over_plain"));
  CHECK(format_report(r).find("sign (auth-plain)") != std::string::npos);
}

TEST_CASE("auth bench refuses a payload over 112 bytes and empty runs") {
  AuthBenchOptions o;
  o.size = 113;
  CHECK_THROWS_AS(run_auth_bench(o), std::invalid_argument);
  o.size = 10;
  o.packets = 0;
  CHECK_THROWS_AS(run_auth_bench(o), std::invalid_argument);
  o.packets = 1;
  o.blocks = 0;
  CHECK_THROWS_AS(run_auth_bench(o), std::invalid_argument);
}
