#include "tacit/cli/json_input.hpp"

#include <cmath>

namespace tacit::cli {

using nlohmann::json;

ObjectReader::ObjectReader(const json& value, std::string path)
    : value_(value), path_(std::move(path)) {
  if (!value_.is_object()) {
    throw InputError(path_ + ": expected an object, got " + type_name(value_));
  }
}

const json& ObjectReader::required(std::string_view key) {
  const json* v = optional(key);
  if (v == nullptr) throw InputError(path_ + ": missing key '" + std::string(key) + "'");
  return *v;
}

const json* ObjectReader::optional(std::string_view key) {
  seen_.emplace(key);
  const auto it = value_.find(std::string(key));
  return it == value_.end() ? nullptr : &*it;
}

std::string ObjectReader::path_of(std::string_view key) const {
  return path_ + "." + std::string(key);
}

void ObjectReader::finish() const {
  for (const auto& [key, unused] : value_.items()) {
    if (!seen_.contains(key)) throw InputError(path_ + ": unknown key '" + key + "'");
  }
}

std::string type_name(const json& v) {
  if (v.is_number_integer() || v.is_number_unsigned()) return "integer";
  if (v.is_number_float()) return "number";
  return v.type_name();
}

double as_number(const json& v, const std::string& path) {
  if (!v.is_number()) throw InputError(path + ": expected a number, got " + type_name(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw InputError(path + ": number is not finite");
  return d;
}

long long as_integer(const json& v, const std::string& path, long long lo, long long hi) {
  auto out_of_range = [&](const std::string& shown) {
    return InputError(path + ": " + shown + " is not in [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "]");
  };
  if (v.is_number_unsigned()) {
    const auto u = v.get<unsigned long long>();
    if (hi < 0 || u > static_cast<unsigned long long>(hi) || static_cast<long long>(u) < lo) {
      throw out_of_range(std::to_string(u));
    }
    return static_cast<long long>(u);
  }
  if (v.is_number_integer()) {
    const auto i = v.get<long long>();
    if (i < lo || i > hi) throw out_of_range(std::to_string(i));
    return i;
  }
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (!std::isfinite(d) || std::floor(d) != d) {
      throw InputError(path + ": expected an integer, got " + v.dump());
    }
    if (d < static_cast<double>(lo) || d > static_cast<double>(hi)) throw out_of_range(v.dump());
    return static_cast<long long>(d);
  }
  throw InputError(path + ": expected an integer, got " + type_name(v));
}

bool as_bool(const json& v, const std::string& path) {
  if (!v.is_boolean()) throw InputError(path + ": expected true or false, got " + type_name(v));
  return v.get<bool>();
}

std::string as_string(const json& v, const std::string& path) {
  if (!v.is_string()) throw InputError(path + ": expected a string, got " + type_name(v));
  return v.get<std::string>();
}

const json& as_array(const json& v, const std::string& path) {
  if (!v.is_array()) throw InputError(path + ": expected an array, got " + type_name(v));
  return v;
}

Vec2 as_vec2(const json& v, const std::string& path) {
  if (!v.is_array() || v.size() != 2) {
    throw InputError(path + ": expected [x, y], got " +
                     (v.is_array() ? "an array of " + std::to_string(v.size()) : type_name(v)));
  }
  return {as_number(v[0], path + "[0]"), as_number(v[1], path + "[1]")};
}

std::vector<Vec2> as_points(const json& v, const std::string& path) {
  std::vector<Vec2> out;
  const json& a = as_array(v, path);
  out.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    out.push_back(as_vec2(a[i], path + "[" + std::to_string(i) + "]"));
  }
  return out;
}

Bounds as_bounds(const json& v, const std::string& path) {
  if (!v.is_array() || v.size() != 4) {
    throw InputError(path + ": expected [xmin, ymin, xmax, ymax], got " +
                     (v.is_array() ? "an array of " + std::to_string(v.size()) : type_name(v)));
  }
  Bounds b{as_number(v[0], path + "[0]"), as_number(v[1], path + "[1]"),
           as_number(v[2], path + "[2]"), as_number(v[3], path + "[3]")};
  if (!(b.xmin < b.xmax) || !(b.ymin < b.ymax)) {
    throw InputError(path + ": needs xmin < xmax and ymin < ymax");
  }
  return b;
}

nlohmann::ordered_json to_json(Vec2 v) {
  // + 0.0 turns -0.0 into 0.0, so outputs never show a signed zero.
  return nlohmann::ordered_json::array({v.x + 0.0, v.y + 0.0});
}

nlohmann::ordered_json to_json(const std::vector<Vec2>& points) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (Vec2 p : points) a.push_back(to_json(p));
  return a;
}

}  // namespace tacit::cli
