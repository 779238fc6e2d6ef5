#pragma once
// Internal helpers for the validate() functions of the parameter structs.
#include <cmath>
#include <stdexcept>
#include <string>

namespace tacit::detail {

inline void require(bool ok, const char* owner, const char* field, const char* what) {
  if (!ok) {
    throw std::invalid_argument(std::string(owner) + "." + field + ": " + what);
  }
}
inline void require_non_negative(double v, const char* owner, const char* field) {
  require(std::isfinite(v) && v >= 0.0, owner, field, "must be finite and >= 0");
}
inline void require_positive(double v, const char* owner, const char* field) {
  require(std::isfinite(v) && v > 0.0, owner, field, "must be finite and > 0");
}
inline void require_unit(double v, const char* owner, const char* field) {
  require(std::isfinite(v) && v >= 0.0 && v <= 1.0, owner, field, "must be in [0, 1]");
}

}  // namespace tacit::detail
