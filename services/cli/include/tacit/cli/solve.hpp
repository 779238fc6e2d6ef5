#pragma once
// `tacit solve <cmd>`: one JSON document in, one JSON document out (docs/cli.md). Every function
// throws InputError (or std::invalid_argument from the core, e.g. a negative utility) for input it
// cannot answer; it never prints and never exits.
#include <span>
#include <string_view>

#include <nlohmann/json.hpp>

namespace tacit::cli {

/// The command names, in the order `tacit solve --help` lists them.
inline constexpr std::string_view kSolveCommands[] = {"assign", "dbscan", "voronoi", "elvd",
                                                      "codec"};

/// {"utility": [[...], ...], "method": "greedy"|"hungarian"} → {"assignment": [...], "total": x}.
nlohmann::ordered_json solve_assign(const nlohmann::json& input);
/// {"points": [[x, y], ...], "eps": e, "min_pts": k} → {"labels": [...]}.
nlohmann::ordered_json solve_dbscan(const nlohmann::json& input);
/// {"sites": [[x, y], ...], "bounds": [xmin, ymin, xmax, ymax]} →
/// {"nodes": [...], "edges": [[i, j], ...], "boundary_nodes": [...]}.
nlohmann::ordered_json solve_voronoi(const nlohmann::json& input);
/// {"sites": [{"at": [x, y], "dir": [dx, dy], "f": len}, ...], "bounds": [...]} →
/// {"nodes": [...], "boundary_nodes": [...], "complete": bool}.
nlohmann::ordered_json solve_elvd(const nlohmann::json& input);
/// {"op": "encode", "event": {...}[, "max_bytes": n]} → {"hex": "..."};
/// {"op": "decode", "hex": "..."[, "expected_sender": id]} → {"event": {...}}; a rejected payload
/// throws InputError "payload rejected: <reason>".
nlohmann::ordered_json solve_codec(const nlohmann::json& input);

/// Dispatches to the command named `command`; throws InputError for an unknown name.
nlohmann::ordered_json solve(std::string_view command, const nlohmann::json& input);

}  // namespace tacit::cli
