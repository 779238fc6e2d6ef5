#include "transport_bench.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <iomanip>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "tacit/process/child_process.hpp"
#include "tacit/transport/inproc.hpp"
#include "tacit/transport/transport.hpp"
#ifdef TACIT_BENCH_HAVE_NETEM
#include "tacit/netem/shaper.hpp"
#endif

namespace tacit::bench {
namespace {

using namespace std::chrono_literals;

constexpr std::uint16_t kTeam = 1;
constexpr std::uint16_t kPingSender = 1;
constexpr std::uint16_t kPongSender = 2;
constexpr const char* kTopicPlain = "tacit_bench";
constexpr const char* kTopicShaped = "tacit_bench_shaped";
constexpr std::uint32_t kProbeBase = 0xF0000000u;

ChannelConfig bench_channel(const std::string& topic, std::uint16_t sender) {
  ChannelConfig c;
  c.topic = topic;
  c.team = kTeam;
  c.sender = sender;
  c.qos.reliable = false;
  c.qos.history_depth = 64;
  c.qos.inbox_capacity = 4096;
  return c;
}

/// Sends pings on one channel and waits for the pongs. `pump` runs the in-process pong (inproc
/// only) and is called after every publish and while waiting.
class Pinger {
 public:
  Pinger(Channel& ch, const Clock& clock, std::function<void()> pump, std::size_t size,
         std::chrono::milliseconds timeout)
      : ch_(ch), clock_(clock), pump_(std::move(pump)), payload_(size), timeout_(timeout) {
    for (std::size_t i = 0; i < size; ++i) payload_[i] = static_cast<std::uint8_t>(i * 7 + 1);
  }

  Channel& channel() { return ch_; }

  /// Probes until the first pong and returns when it arrived; nullopt if none within `limit`.
  std::optional<std::chrono::steady_clock::time_point> handshake(std::chrono::milliseconds limit) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    std::uint32_t k = 0;
    while (std::chrono::steady_clock::now() < deadline) {
      if (send(kProbeBase + k++) != TransportStatus::ok) return std::nullopt;
      if (await(kProbeBase, 0xFFFFFFFFu, 50ms)) {
        const auto first = std::chrono::steady_clock::now();
        std::this_thread::sleep_for(100ms);  // late probe pongs
        drain();
        return first;
      }
    }
    return std::nullopt;
  }

  /// One round trip; adds to `r`.
  void round_trip(PathResult& r, bool record) {
    const std::uint32_t seq = next_seq_++;
    const TimeNs t0 = clock_.now_ns();
    const TransportStatus st = send(seq);
    const TimeNs t1 = clock_.now_ns();
    if (!record) {
      if (st == TransportStatus::ok) await(seq, seq, timeout_);
      return;
    }
    ++r.attempted;
    if (st != TransportStatus::ok) {
      ++r.refused;
      return;
    }
    send_calls_.push_back(t1 - t0);
    if (await(seq, seq, timeout_)) {
      ++r.completed;
      rtts_.push_back(clock_.now_ns() - t0);
    } else {
      ++r.lost;
    }
  }

  /// Window of `window` samples in flight until `total` were sent.
  ThroughputResult throughput(std::uint32_t total, std::uint32_t window) {
    ThroughputResult t;
    t.window = window;
    std::map<std::uint32_t, TimeNs> in_flight;
    std::uint32_t sent = 0;
    const auto start = std::chrono::steady_clock::now();
    auto last_progress = start;
    std::vector<ReceivedPacket> got;
    while (sent < total || !in_flight.empty()) {
      while (sent < total && in_flight.size() < window) {
        const std::uint32_t seq = next_seq_++;
        if (send(seq) == TransportStatus::ok) in_flight.emplace(seq, clock_.now_ns());
        ++sent;
      }
      if (pump_) pump_();
      if (ch_.wait(5ms)) {
        got.clear();
        ch_.take(got);
        for (const auto& p : got) {
          if (in_flight.erase(p.packet.sequence) > 0) {
            ++t.completed;
            last_progress = std::chrono::steady_clock::now();
          }
        }
      }
      if (std::chrono::steady_clock::now() - last_progress > timeout_) {
        t.lost += static_cast<std::uint32_t>(in_flight.size());
        in_flight.clear();
        last_progress = std::chrono::steady_clock::now();
      }
    }
    t.seconds = std::chrono::duration<double>(last_progress - start).count();
    if (t.seconds > 0) {
      t.round_trips_per_s = t.completed / t.seconds;
      t.payload_mbit_per_s = t.round_trips_per_s * 2.0 * payload_.size() * 8.0 / 1e6;
    }
    return t;
  }

  void finish(PathResult& r) {
    r.rtt = summarize(rtts_);
    r.send_call = summarize(send_calls_);
    r.backend = ch_.backend_name();
  }

 private:
  TransportStatus send(std::uint32_t seq) {
    TeamPacket p;
    p.team = kTeam;
    p.sender = kPingSender;
    p.sequence = seq;
    p.send_stamp_ns = clock_.now_ns();
    p.payload = payload_;
    const TransportStatus st = ch_.publish_packet(p);
    if (pump_) pump_();
    return st;
  }

  /// Waits for a pong with sequence in [lo, hi]; older pongs are dropped.
  bool await(std::uint32_t lo, std::uint32_t hi, std::chrono::milliseconds limit) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    for (;;) {
      if (pump_) pump_();
      got_.clear();
      ch_.take(got_);
      for (const auto& p : got_)
        if (p.packet.sequence >= lo && p.packet.sequence <= hi) return true;
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left <= 0ns) return false;
      if (!pump_) ch_.wait(std::min<std::chrono::nanoseconds>(left, 50ms));
    }
  }

  void drain() {
    if (pump_) pump_();
    got_.clear();
    ch_.take(got_);
  }

  Channel& ch_;
  const Clock& clock_;
  std::function<void()> pump_;
  std::vector<std::uint8_t> payload_;
  std::chrono::milliseconds timeout_;
  std::uint32_t next_seq_ = 0;
  std::vector<ReceivedPacket> got_;
  std::vector<std::int64_t> rtts_;
  std::vector<std::int64_t> send_calls_;
};

/// Echoes everything from others on `ch` with our sender id.
void echo_all(Channel& ch, std::vector<ReceivedPacket>& scratch) {
  scratch.clear();
  ch.take(scratch);
  for (auto& r : scratch) {
    r.packet.sender = kPongSender;
    ch.publish_packet(r.packet);
  }
}

std::unique_ptr<Channel> maybe_shape(std::unique_ptr<Channel> inner, const std::string& profile,
                                     const Clock& clock, std::uint64_t seed) {
#ifdef TACIT_BENCH_HAVE_NETEM
  return make_shaped_channel(std::move(inner), load_shaper_profile(profile), clock, seed);
#else
  (void)inner;
  (void)clock;
  (void)seed;
  throw std::runtime_error("--shaper " + profile +
                           ": the netem shaper is not available in this build");
#endif
}

double ratio(double a, double b) {
  return b > 0 ? a / b : 0.0;
}

}  // namespace

TransportBenchReport run_transport_bench(const TransportBenchOptions& o,
                                         const std::string& self_exe) {
  TransportBenchReport report;
  report.options = o;
  report.peer_transport = o.peer_transport.empty() ? o.transport : o.peer_transport;
  if (o.size > kMaxTeamPayload)
    throw std::runtime_error("--size " + std::to_string(o.size) + " over the 128-byte limit");
  if (o.samples == 0 || o.blocks == 0 || o.window == 0)
    throw std::runtime_error("--samples, --blocks and --window must be > 0");
  const bool inproc = o.transport == "inproc";
  if (inproc != (report.peer_transport == "inproc"))
    throw std::runtime_error(
        "inproc pings only an inproc pong in this process "
        "(--transport inproc --peer-transport inproc)");
  const bool shaped = !o.shaper.empty();

  SteadyClock clock;
  InprocBus bus;
  TransportConfig tc;
  tc.backend = o.transport;
  tc.domain_id = o.domain;
  auto transport = make_transport(tc, {&clock, &bus});

  const auto open_start = std::chrono::steady_clock::now();
  auto plain = transport->open_channel(bench_channel(kTopicPlain, kPingSender));
  std::unique_ptr<Channel> shaped_ch;
  if (shaped)
    shaped_ch = maybe_shape(transport->open_channel(bench_channel(kTopicShaped, kPingSender)),
                            o.shaper, clock, o.seed);

  // The pong: a child process, or (inproc) channels of this process pumped inline.
  std::unique_ptr<ChildProcess> pong;
  std::vector<std::unique_ptr<Channel>> inproc_pongs;
  std::vector<ReceivedPacket> pong_scratch;
  std::function<void()> pump;
  if (inproc) {
    inproc_pongs.push_back(transport->open_channel(bench_channel(kTopicPlain, kPongSender)));
    if (shaped)
      inproc_pongs.push_back(transport->open_channel(bench_channel(kTopicShaped, kPongSender)));
    pump = [&] {
      for (auto& c : inproc_pongs) echo_all(*c, pong_scratch);
    };
  } else {
    std::vector<std::string> argv{
        self_exe,   "transport-pong",         "--transport", report.peer_transport,
        "--domain", std::to_string(o.domain), "--topic",     kTopicPlain};
    if (shaped) {
      argv.push_back("--topic");
      argv.push_back(kTopicShaped);
    }
    // stdin: closing it is the pong's "stop"; its stderr is ours.
    ChildOptions co;
    co.stdin_from = ChildOptions::Input::pipe;
    co.stdout_to = ChildOptions::Output::pipe;
    co.grace = 3000ms;
    pong = std::make_unique<ChildProcess>(argv, co);
    report.peer_pid = pong->pid();
    if (!pong->wait_for_line("PONG READY", 20000ms))
      throw std::runtime_error("the pong process (" + report.peer_transport +
                               ") did not start; see its stderr");
  }

  Pinger ping_plain(*plain, clock, pump, o.size, std::chrono::milliseconds(o.timeout_ms));
  std::optional<Pinger> ping_shaped;
  if (shaped)
    ping_shaped.emplace(*shaped_ch, clock, pump, o.size, std::chrono::milliseconds(o.timeout_ms));

  const auto first_pong = ping_plain.handshake(30000ms);
  if (!first_pong)
    throw std::runtime_error("no pong on the unshaped path within 30 s (discovery failed?)");
  report.matching_ms = std::chrono::duration<double, std::milli>(*first_pong - open_start).count();
  if (ping_shaped && !ping_shaped->handshake(30000ms))
    throw std::runtime_error(
        "no pong on the shaped path within 30 s (does the profile lose "
        "or refuse everything?)");

  report.unshaped.name = "unshaped";
  PathResult shaped_result;
  shaped_result.name = "shaped";
  for (std::uint32_t i = 0; i < o.warmup; ++i) {
    ping_plain.round_trip(report.unshaped, false);
    if (ping_shaped) ping_shaped->round_trip(shaped_result, false);
  }
  // Alternate the paths in blocks so that both see the same machine noise.
  double plain_s = 0, shaped_s = 0;
  for (std::uint32_t b = 0; b < o.blocks; ++b) {
    const std::uint32_t n = o.samples / o.blocks + (b < o.samples % o.blocks ? 1 : 0);
    auto t0 = std::chrono::steady_clock::now();
    for (std::uint32_t i = 0; i < n; ++i) ping_plain.round_trip(report.unshaped, true);
    auto t1 = std::chrono::steady_clock::now();
    plain_s += std::chrono::duration<double>(t1 - t0).count();
    if (ping_shaped) {
      for (std::uint32_t i = 0; i < n; ++i) ping_shaped->round_trip(shaped_result, true);
      shaped_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    }
  }
  ping_plain.finish(report.unshaped);
  report.unshaped.round_trips_per_s = plain_s > 0 ? report.unshaped.completed / plain_s : 0;
  if (ping_shaped) {
    ping_shaped->finish(shaped_result);
    shaped_result.round_trips_per_s = shaped_s > 0 ? shaped_result.completed / shaped_s : 0;
    report.shaper_rtt_ratio = ratio(shaped_result.rtt.median_ns, report.unshaped.rtt.median_ns);
    report.shaper_send_call_ratio =
        ratio(shaped_result.send_call.median_ns, report.unshaped.send_call.median_ns);
    report.shaper_cost_ns_per_round_trip =
        shaped_result.rtt.median_ns - report.unshaped.rtt.median_ns;
    report.shaped = shaped_result;
  }
  report.throughput = ping_plain.throughput(o.samples, o.window);

  if (pong) {
    pong->close_stdin();
    if (!pong->wait(5000ms)) pong->kill();
  }
  return report;
}

int run_transport_pong(const std::string& transport, std::uint32_t domain,
                       const std::vector<std::string>& topics) {
  SteadyClock clock;
  TransportConfig tc;
  tc.backend = transport;
  tc.domain_id = domain;
  auto t = make_transport(tc, {&clock, nullptr});
  std::vector<std::unique_ptr<Channel>> channels;
  for (const auto& topic : topics)
    channels.push_back(t->open_channel(bench_channel(topic, kPongSender)));
  std::atomic<bool> stop{false};
  std::vector<std::thread> threads;
  for (auto& ch : channels) {
    threads.emplace_back([&stop, c = ch.get()] {
      std::vector<ReceivedPacket> scratch;
      while (!stop.load(std::memory_order_relaxed)) {
        if (c->wait(20ms)) echo_all(*c, scratch);
      }
    });
  }
  std::fputs("PONG READY\n", stdout);
  std::fflush(stdout);
  char buf[256];
  while (::read(STDIN_FILENO, buf, sizeof buf) > 0) {
  }
  stop = true;
  for (auto& th : threads) th.join();
  return 0;
}

namespace {

std::string us(double ns) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << ns / 1000.0;
  return s.str();
}

nlohmann::json summary_json(const LatencySummary& s) {
  return {{"count", s.count},         {"min_us", s.min_ns / 1e3}, {"median_us", s.median_ns / 1e3},
          {"p99_us", s.p99_ns / 1e3}, {"max_us", s.max_ns / 1e3}, {"mean_us", s.mean_ns / 1e3}};
}

nlohmann::json path_json(const PathResult& p) {
  return {{"name", p.name},
          {"backend", p.backend},
          {"attempted", p.attempted},
          {"completed", p.completed},
          {"lost", p.lost},
          {"refused", p.refused},
          {"round_trip", summary_json(p.rtt)},
          {"send_call", summary_json(p.send_call)},
          {"round_trips_per_s", p.round_trips_per_s}};
}

}  // namespace

nlohmann::json report_json(const TransportBenchReport& r) {
  nlohmann::json j;
  j["benchmark"] = "transport";
  j["transport"] = r.options.transport;
  j["peer_transport"] = r.peer_transport;
  j["peer_pid"] = r.peer_pid;
  j["payload_bytes"] = r.options.size;
  j["samples"] = r.options.samples;
  j["warmup"] = r.options.warmup;
  j["domain"] = r.options.domain;
  j["matching_ms"] = r.matching_ms;
  j["paths"] = nlohmann::json::array({path_json(r.unshaped)});
  if (r.shaped) {
    j["paths"].push_back(path_json(*r.shaped));
    j["shaper"] = {{"profile", r.options.shaper},
                   {"seed", r.options.seed},
                   {"round_trip_median_ratio", r.shaper_rtt_ratio},
                   {"send_call_median_ratio", r.shaper_send_call_ratio},
                   {"cost_us_per_round_trip", r.shaper_cost_ns_per_round_trip / 1e3}};
  }
  j["throughput"] = {{"window", r.throughput.window},
                     {"completed", r.throughput.completed},
                     {"lost", r.throughput.lost},
                     {"seconds", r.throughput.seconds},
                     {"round_trips_per_s", r.throughput.round_trips_per_s},
                     {"payload_mbit_per_s", r.throughput.payload_mbit_per_s}};
  return j;
}

std::string format_report(const TransportBenchReport& r) {
  std::ostringstream s;
  s << "tacit-bench transport: " << r.options.transport << " (ping) <-> " << r.peer_transport
    << " (pong" << (r.peer_pid ? ", pid " + std::to_string(r.peer_pid) : ", in-process") << "), "
    << r.options.size << "-byte payloads, " << r.options.samples << " samples per path, domain "
    << r.options.domain << "\n";
  s << "first pong after " << std::fixed << std::setprecision(0) << r.matching_ms
    << " ms (discovery + matching)\n\n";
  s << std::left << std::setw(10) << "path" << std::right << std::setw(9) << "done" << std::setw(7)
    << "lost" << std::setw(8) << "refused" << std::setw(12) << "median_us" << std::setw(10)
    << "p99_us" << std::setw(10) << "mean_us" << std::setw(12) << "rt/s" << std::setw(14)
    << "send_call_us"
    << "\n";
  auto row = [&](const PathResult& p) {
    s << std::left << std::setw(10) << p.name << std::right << std::setw(9) << p.completed
      << std::setw(7) << p.lost << std::setw(8) << p.refused << std::setw(12) << us(p.rtt.median_ns)
      << std::setw(10) << us(p.rtt.p99_ns) << std::setw(10) << us(p.rtt.mean_ns) << std::setw(12)
      << std::setprecision(0) << p.round_trips_per_s << std::setw(14) << us(p.send_call.median_ns)
      << "\n";
  };
  row(r.unshaped);
  if (r.shaped) {
    row(*r.shaped);
    s << "\nshaper (" << r.options.shaper << "): round-trip median x" << std::setprecision(2)
      << r.shaper_rtt_ratio << " (" << (r.shaper_cost_ns_per_round_trip >= 0 ? "+" : "")
      << us(r.shaper_cost_ns_per_round_trip) << " us per round trip), publish call median x"
      << r.shaper_send_call_ratio << "\n";
  }
  s << "\nthroughput (unshaped, " << r.throughput.window << " in flight): " << std::setprecision(0)
    << r.throughput.round_trips_per_s << " round trips/s = " << std::setprecision(1)
    << r.throughput.payload_mbit_per_s << " Mbit/s payload both ways, " << r.throughput.completed
    << " done, " << r.throughput.lost << " lost\n";
  return s.str();
}

}  // namespace tacit::bench
