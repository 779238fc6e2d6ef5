#include "auth_bench.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include "tacit/transport/authenticated_channel.hpp"
#include "tacit/transport/inproc.hpp"
#include "tacit/transport/transport.hpp"

namespace tacit::bench {

namespace {

std::string read_loadavg() {
  std::ifstream in("/proc/loadavg");
  std::string line;
  std::getline(in, line);
  return line;
}

using Steady = std::chrono::steady_clock;

double ns_since(Steady::time_point t0) {
  return static_cast<double>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(Steady::now() - t0).count());
}

/// Per-packet time of `n` publishes of `payload`.
double time_publish(Channel& tx, const std::vector<std::uint8_t>& payload, std::size_t n) {
  const auto t0 = Steady::now();
  for (std::size_t i = 0; i < n; ++i) {
    if (tx.publish(payload) != TransportStatus::ok)
      throw std::runtime_error("auth bench: publish failed on " + tx.backend_name());
  }
  return ns_since(t0) / static_cast<double>(n);
}

/// Per-packet time of taking everything; `expected` packets must come out.
double time_take(Channel& rx, std::vector<ReceivedPacket>& out, std::size_t n,
                 std::size_t expected) {
  out.clear();
  const auto t0 = Steady::now();
  const std::size_t got = rx.take(out);
  const double ns = ns_since(t0) / static_cast<double>(n);
  if (got != expected)
    throw std::runtime_error("auth bench: " + rx.backend_name() + " took " + std::to_string(got) +
                             " packets, expected " + std::to_string(expected));
  return ns;
}

std::int64_t to_sample(double ns) {
  return static_cast<std::int64_t>(ns * 1000.0 + 0.5);
}

/// Summary of samples stored in 1/1000 ns (LatencySummary keeps integers).
LatencySummary summarize_milli(const std::vector<std::int64_t>& milli) {
  LatencySummary s = summarize(milli);
  for (double* v : {&s.min_ns, &s.median_ns, &s.p99_ns, &s.max_ns, &s.mean_ns}) *v /= 1000.0;
  return s;
}

double ratio(double num, double den) {
  return den > 0 ? num / den : 0.0;
}

}  // namespace

AuthBenchReport run_auth_bench(const AuthBenchOptions& o) {
  if (o.packets == 0 || o.blocks == 0)
    throw std::invalid_argument("auth bench: packets and blocks must be >= 1");
  if (o.size > kMaxAuthenticatedPayload)
    throw std::invalid_argument("auth bench: size " + std::to_string(o.size) + " > " +
                                std::to_string(kMaxAuthenticatedPayload) +
                                " (128 minus the trailer)");
  std::mt19937_64 rng(o.seed);
  TeamKey key;
  for (auto& b : key.bytes) b = static_cast<std::uint8_t>(rng() | 1u);
  std::vector<std::uint8_t> payload(o.size);
  for (auto& b : payload) b = static_cast<std::uint8_t>(rng());
  std::vector<std::uint8_t> forged(kMaxTeamPayload);
  for (auto& b : forged) b = static_cast<std::uint8_t>(rng());

  SteadyClock clock;
  InprocBus bus;
  auto transport = make_inproc_transport({}, {&clock, &bus});
  auto open = [&](const char* topic, std::uint16_t sender) {
    ChannelConfig c;
    c.topic = topic;
    c.team = 1;
    c.sender = sender;
    c.qos.inbox_capacity = o.packets + 16;
    return transport->open_channel(c);
  };
  auto wrap = [&](std::unique_ptr<Channel> inner, std::uint16_t sender) {
    AuthChannelOptions a;
    a.team = 1;
    a.sender = sender;
    return std::make_unique<AuthenticatedChannel>(std::move(inner), key, clock, a);
  };
  auto plain_tx = open("plain", 1);
  auto plain_rx = open("plain", 2);
  auto auth_tx = wrap(open("auth", 1), 1);
  auto auth_rx = wrap(open("auth", 2), 2);
  auto eve = open("forged", 3);
  auto forged_rx = wrap(open("forged", 2), 2);

  std::vector<std::int64_t> plain_pub, auth_pub, plain_take, auth_take, forged_take, sign, verify;
  std::vector<ReceivedPacket> out;
  out.reserve(o.packets);
  const std::size_t n = o.packets;
  for (std::size_t block = 0; block <= o.blocks; ++block) {
    const bool measured = block > 0;  // block 0 warms caches and allocators up
    double pp = 0, ap = 0, pt = 0, at = 0;
    if (block % 2 == 0) {
      pp = time_publish(*plain_tx, payload, n);
      pt = time_take(*plain_rx, out, n, n);
      ap = time_publish(*auth_tx, payload, n);
      at = time_take(*auth_rx, out, n, n);
    } else {
      ap = time_publish(*auth_tx, payload, n);
      at = time_take(*auth_rx, out, n, n);
      pp = time_publish(*plain_tx, payload, n);
      pt = time_take(*plain_rx, out, n, n);
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (eve->publish(forged) != TransportStatus::ok)
        throw std::runtime_error("auth bench: forged publish failed");
    }
    const double ft = time_take(*forged_rx, out, n, 0);
    if (!measured) continue;
    plain_pub.push_back(to_sample(pp));
    auth_pub.push_back(to_sample(ap));
    plain_take.push_back(to_sample(pt));
    auth_take.push_back(to_sample(at));
    forged_take.push_back(to_sample(ft));
    sign.push_back(to_sample(ap - pp));
    verify.push_back(to_sample(at - pt));
  }

  AuthBenchReport r;
  r.options = o;
  r.trailer_bytes = kAuthTrailerBytes;
  r.max_payload = kMaxAuthenticatedPayload;
  r.plain_publish = summarize_milli(plain_pub);
  r.auth_publish = summarize_milli(auth_pub);
  r.plain_take = summarize_milli(plain_take);
  r.auth_take = summarize_milli(auth_take);
  r.forged_take = summarize_milli(forged_take);
  r.sign_overhead = summarize_milli(sign);
  r.verify_overhead = summarize_milli(verify);
  r.accepted = auth_rx->auth_counters().accepted;
  r.rejected_bad_mac = forged_rx->auth_counters().rejected_bad_mac;
  const std::uint64_t total = static_cast<std::uint64_t>(n) * (o.blocks + 1);
  if (r.accepted != total || r.rejected_bad_mac != total)
    throw std::runtime_error("auth bench: accepted " + std::to_string(r.accepted) +
                             ", forged rejected " + std::to_string(r.rejected_bad_mac) +
                             ", expected " + std::to_string(total) + " each");
  r.load = read_loadavg();
  return r;
}

nlohmann::ordered_json report_json(const AuthBenchReport& r) {
  auto us = [](double ns) { return ns / 1000.0; };
  auto path = [&](const LatencySummary& s) {
    return nlohmann::ordered_json{{"median_us", us(s.median_ns)},
                                  {"p99_us", us(s.p99_ns)},
                                  {"min_us", us(s.min_ns)},
                                  {"blocks", s.count}};
  };
  nlohmann::ordered_json j;
  j["bench"] = "auth";
  j["packets_per_block"] = r.options.packets;
  j["blocks"] = r.options.blocks;
  j["payload_bytes"] = r.options.size;
  j["seed"] = r.options.seed;
  j["loadavg"] = r.load;
  j["trailer_bytes"] = r.trailer_bytes;
  j["max_payload_bytes"] = r.max_payload;
  j["trailer_share_of_128"] = static_cast<double>(r.trailer_bytes) / 128.0;
  j["per_packet"] = {
      {"plain_publish", path(r.plain_publish)},    {"auth_publish", path(r.auth_publish)},
      {"plain_take", path(r.plain_take)},          {"auth_take", path(r.auth_take)},
      {"forged_take", path(r.forged_take)},        {"sign_overhead", path(r.sign_overhead)},
      {"verify_overhead", path(r.verify_overhead)}};
  j["ratios"] = {
      {"auth_publish_over_plain", ratio(r.auth_publish.median_ns, r.plain_publish.median_ns)},
      {"auth_take_over_plain", ratio(r.auth_take.median_ns, r.plain_take.median_ns)},
      {"forged_take_over_plain_take", ratio(r.forged_take.median_ns, r.plain_take.median_ns)}};
  j["accepted"] = r.accepted;
  j["forged_rejected_bad_mac"] = r.rejected_bad_mac;
  return j;
}

std::string format_report(const AuthBenchReport& r) {
  std::string s;
  char line[256];
  std::snprintf(line, sizeof line,
                "tacit-bench auth: %zu blocks x %zu packets, payload %zu B (+%zu B trailer = "
                "%zu B; max payload %zu of 128), load %s\n",
                r.options.blocks, r.options.packets, r.options.size, r.trailer_bytes,
                r.options.size + r.trailer_bytes, r.max_payload, r.load.c_str());
  s += line;
  s += "per packet (µs)       median      p99      min\n";
  auto row = [&](const char* name, const LatencySummary& v) {
    std::snprintf(line, sizeof line, "  %-18s %8.3f %8.3f %8.3f\n", name, v.median_ns / 1000.0,
                  v.p99_ns / 1000.0, v.min_ns / 1000.0);
    s += line;
  };
  row("plain publish", r.plain_publish);
  row("auth publish", r.auth_publish);
  row("plain take", r.plain_take);
  row("auth take", r.auth_take);
  row("forged take", r.forged_take);
  row("sign (auth-plain)", r.sign_overhead);
  row("verify (auth-plain)", r.verify_overhead);
  std::snprintf(line, sizeof line,
                "ratios: auth/plain publish %.2f, auth/plain take %.2f, forged/plain take %.2f\n",
                ratio(r.auth_publish.median_ns, r.plain_publish.median_ns),
                ratio(r.auth_take.median_ns, r.plain_take.median_ns),
                ratio(r.forged_take.median_ns, r.plain_take.median_ns));
  s += line;
  std::snprintf(line, sizeof line, "accepted %llu, forged rejected (bad_mac) %llu\n",
                static_cast<unsigned long long>(r.accepted),
                static_cast<unsigned long long>(r.rejected_bad_mac));
  s += line;
  return s;
}

}  // namespace tacit::bench
