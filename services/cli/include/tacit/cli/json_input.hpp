#pragma once
// Strict reading of JSON input for `tacit solve`: every accessor checks the type, finiteness and
// range of what it reads and throws InputError naming the JSON path ("utility[1][0]: expected a
// number, got string"). Unknown keys are refused, so a misspelt key never goes unnoticed.
#include <cstddef>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "tacit/core/field.hpp"
#include "tacit/core/vec2.hpp"

namespace tacit::cli {

/// Bad input (malformed, wrong type, missing or unknown key, value out of range). `tacit` turns
/// it into a one-line message on stderr and exit code 2.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Reads the members of one JSON object. Throws InputError from the constructor if `value` is
/// not an object. Call finish() after the last read: it throws InputError for every key that was
/// never asked for.
class ObjectReader {
 public:
  ObjectReader(const nlohmann::json& value, std::string path);

  /// The member `key`; throws InputError "<path>: missing key 'key'" if absent.
  const nlohmann::json& required(std::string_view key);
  /// The member `key`, or nullptr if absent.
  const nlohmann::json* optional(std::string_view key);
  /// Path of member `key` for messages ("event.pose" etc.).
  std::string path_of(std::string_view key) const;
  /// Throws InputError naming the first key (in key order) that was not read.
  void finish() const;

 private:
  const nlohmann::json& value_;
  std::string path_;
  std::set<std::string, std::less<>> seen_;
};

/// Name of the JSON type of `v` ("string", "array", ...).
std::string type_name(const nlohmann::json& v);

/// A finite number. Throws InputError otherwise.
double as_number(const nlohmann::json& v, const std::string& path);
/// An integral number (3 or 3.0) in [lo, hi]. Throws InputError otherwise.
long long as_integer(const nlohmann::json& v, const std::string& path, long long lo, long long hi);
bool as_bool(const nlohmann::json& v, const std::string& path);
std::string as_string(const nlohmann::json& v, const std::string& path);
/// The array itself (for iteration); throws InputError if `v` is not an array.
const nlohmann::json& as_array(const nlohmann::json& v, const std::string& path);
/// [x, y] with finite numbers.
Vec2 as_vec2(const nlohmann::json& v, const std::string& path);
/// [[x, y], ...] (may be empty).
std::vector<Vec2> as_points(const nlohmann::json& v, const std::string& path);
/// [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax.
Bounds as_bounds(const nlohmann::json& v, const std::string& path);

/// [x, y].
nlohmann::ordered_json to_json(Vec2 v);
nlohmann::ordered_json to_json(const std::vector<Vec2>& points);

}  // namespace tacit::cli
