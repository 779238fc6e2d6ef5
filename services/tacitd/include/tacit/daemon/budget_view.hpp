#pragma once
#include <cstdint>

namespace tacit {

/// The team's packet count as this robot knows it (the shaper's budget, or a GameController).
class BudgetView {
 public:
  virtual ~BudgetView() = default;
  virtual std::uint64_t used() const = 0;
  virtual std::uint64_t remaining() const = 0;
};

}  // namespace tacit
