#pragma once
// `tacit-bench core`: per-stage and whole-pipeline time per tick of the core (Ψ, δ, f, V with
// PVD / ELVD, coordinate with greedy / Hungarian Φ, codec, TeamAgent::tick) on seeded scenes of
// 7v7, 20+20, 50+50 and 100+100 robots. Each measured tick runs every stage once, in the same
// order, so all stages of a scene see the same machine noise; the report gives medians and p99
// and ratios against baselines of the same run (ELVD ÷ PVD, Hungarian ÷ greedy, scene ÷ 7v7).
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "latency_stats.hpp"

namespace tacit::bench {

struct CoreBenchOptions {
  std::size_t ticks = 500;                 ///< measured ticks per scene (>= 1)
  std::uint64_t seed = 1;                  ///< scenes, noise and particle filters derive from it
  std::vector<int> sizes{7, 20, 50, 100};  ///< agents = opponents per scene, each >= 2
};

/// One stage of one scene: time per tick (ns samples summarised).
struct StageTiming {
  std::string name;
  LatencySummary time;
};

struct SceneReport {
  std::string label;  ///< "7v7", "20+20", ...
  int agents = 0;
  int opponents = 0;
  std::size_t dwm_obstacles = 0;    ///< obstacles f merged (last tick)
  std::size_t pvd_nodes = 0;        ///< V's nodes (last tick)
  std::size_t elvd_nodes = 0;       ///< nodes of the certified ELVD (TeamAgent's mode)
  std::size_t elvd_incomplete = 0;  ///< ticks whose certified ELVD reported complete = false
  bool has_tick = false;            ///< TeamAgent::tick measured (team size <= 20)
  std::vector<StageTiming> stages;
  /// Median of the named stage in ns; throws std::out_of_range for an unknown stage.
  double median(const std::string& stage) const;
  bool has(const std::string& stage) const;
};

struct CoreBenchReport {
  CoreBenchOptions options;
  std::string load;  ///< /proc/loadavg at the end of the run
  std::vector<SceneReport> scenes;
};

/// Runs the benchmark. Throws std::invalid_argument for ticks == 0 or a size < 2, and lets the
/// core's own exceptions through (a stage that throws is a bug to report, not a figure).
CoreBenchReport run_core_bench(const CoreBenchOptions& options);

/// The report as JSON: options, load, per scene the stage medians / p99 (µs), ratios, scaling
/// against the first scene, and the targets (met / not met).
nlohmann::ordered_json report_json(const CoreBenchReport& report);

/// The report as a text table (same content as the JSON).
std::string format_report(const CoreBenchReport& report);

/// The report as Markdown tables (stage medians and p99 per scene, the ratios, the targets): what
/// docs/performance.md shows, written by `tacit-bench core --markdown`.
std::string format_markdown(const CoreBenchReport& report);

}  // namespace tacit::bench
