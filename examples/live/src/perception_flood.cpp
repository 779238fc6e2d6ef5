// tacit-perception-flood: publishes perception for one robot on tacit_local_perception at a high
// rate, a fraction of it malformed (NaN, off-field, unknown kinds, time going backwards), to soak
// a tacitd: memory must stay bounded and nothing may crash (bench/memory_soak.sh).
//
//   tacit-perception-flood --robot R --hz 1000 --duration S [--bad 0.1] [--transport T]
//                          [--domain D] [--seed S]
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <iostream>
#include <random>
#include <thread>

#include "tacit/transport/local_channel.hpp"
#include "tacit/transport/transport.hpp"

int main(int argc, char** argv) {
  using namespace tacit;
  int robot = 1;
  double hz = 1000.0, duration = 60.0, bad = 0.1;
  std::string transport = "cyclonedds";
  std::uint32_t domain = 0;
  std::uint64_t seed = 1;
  CLI::App app{"tacit-perception-flood: perception at a high rate, some of it malformed"};
  app.add_option("--robot", robot, "robot id")->check(CLI::Range(1, 20));
  app.add_option("--hz", hz, "samples per second")->check(CLI::Range(1.0, 20000.0));
  app.add_option("--duration", duration, "seconds")->check(CLI::Range(0.1, 86400.0));
  app.add_option("--bad", bad, "fraction of malformed samples")->check(CLI::Range(0.0, 1.0));
  app.add_option("--transport", transport)->check(CLI::IsMember({"cyclonedds", "fastdds"}));
  app.add_option("--domain", domain)->check(CLI::Range(0, 232));
  app.add_option("--seed", seed);
  CLI11_PARSE(app, argc, argv);

  SteadyClock clock;
  std::unique_ptr<Transport> dds;
  std::unique_ptr<LocalChannel> out;
  try {
    TransportConfig tc;
    tc.backend = transport;
    tc.domain_id = domain;
    dds = make_transport(tc, TransportContext{&clock, nullptr});
    LocalChannelConfig lc;
    lc.publish = kLocalPerception;
    out = dds->open_local(lc);
  } catch (const std::exception& e) {
    std::cerr << "tacit-perception-flood: " << e.what() << "\n";
    return 1;
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto t0 = std::chrono::steady_clock::now();
  const auto period = std::chrono::duration<double>(1.0 / hz);
  std::uint64_t sent = 0, malformed = 0, refused = 0;
  for (std::uint64_t k = 0;; ++k) {
    const double t = k / hz;
    if (t >= duration) break;
    local::PerceptionInput p;
    p.robot = static_cast<std::uint16_t>(robot);
    p.match_time = t;
    p.odom_dx = static_cast<float>(0.25 / hz);
    p.balls.push_back({static_cast<float>(1.0 + u(rng)), static_cast<float>(u(rng) - 0.5)});
    for (int i = 0; i < 8; ++i)
      p.obstacles.push_back({static_cast<float>(3 * u(rng)), static_cast<float>(3 * u(rng) - 1.5),
                             1, true, static_cast<float>(6 * u(rng) - 3)});
    for (int i = 0; i < 6; ++i)
      p.landmarks.push_back({static_cast<std::int16_t>(i), static_cast<float>(1 + 3 * u(rng)),
                             static_cast<float>(2 * u(rng) - 1)});
    if (u(rng) < bad) {
      ++malformed;
      switch (k % 5) {
        case 0:
          p.balls[0].x = std::nanf("");
          break;
        case 1:
          p.obstacles[0].x = 400.0F;
          break;
        case 2:
          p.obstacles[1].kind = 9;
          break;
        case 3:
          p.match_time = t - 5.0;
          break;
        default:
          p.landmarks[0].id = 999;
          break;
      }
    }
    if (out->publish(p) == TransportStatus::ok)
      ++sent;
    else
      ++refused;
    std::this_thread::sleep_until(t0 +
                                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      period * static_cast<double>(k + 1)));
  }
  std::cout << "sent " << sent << " (malformed " << malformed << "), refused " << refused << "\n";
  out->close();
  out.reset();
  dds.reset();
  return 0;
}
