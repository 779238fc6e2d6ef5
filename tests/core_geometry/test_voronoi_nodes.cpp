#include <catch2/catch.hpp>

#include <limits>
#include <stdexcept>
#include <vector>

#include "tacit/core/voronoi_nodes.hpp"

using namespace tacit;
using Catch::Matchers::WithinAbs;

TEST_CASE("nearest_node: nearest index / ties to the lowest / empty and non-finite") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Vec2> nodes{{0, 0}, {2, 0}, {1, 1}, {2, 0}};
  CHECK(nearest_node({1.9, 0.2}, nodes) == std::optional<std::size_t>{1});
  CHECK(nearest_node({1.0, 0.0}, std::vector<Vec2>{{0, 0}, {2, 0}}) ==
        std::optional<std::size_t>{0});  // equidistant: lowest index
  CHECK(nearest_node({1.0, 0.9}, nodes) == std::optional<std::size_t>{2});
  CHECK_FALSE(nearest_node({0, 0}, std::vector<Vec2>{}).has_value());
  CHECK_FALSE(nearest_node({nan, 0}, nodes).has_value());
  CHECK(nearest_node({0, 0}, std::vector<Vec2>{{nan, 0}, {5, 5}}) == std::optional<std::size_t>{1});
  CHECK_FALSE(nearest_node({0, 0}, std::vector<Vec2>{{nan, 0}}).has_value());
}

TEST_CASE("offset_toward: moves by at most max_step and never overshoots") {
  const Vec2 r = offset_toward({0, 0}, {3, 4}, 1.0);
  CHECK_THAT(r.x, WithinAbs(0.6, 1e-15));
  CHECK_THAT(r.y, WithinAbs(0.8, 1e-15));
  CHECK(offset_toward({0, 0}, {3, 4}, 5.0) == Vec2{3, 4});   // exactly reaches
  CHECK(offset_toward({0, 0}, {3, 4}, 50.0) == Vec2{3, 4});  // no overshoot
  CHECK(offset_toward({1, 2}, {3, 4}, 0.0) == Vec2{1, 2});
  CHECK(offset_toward({1, 2}, {1, 2}, 1.0) == Vec2{1, 2});
}

TEST_CASE("offset_toward: invalid input throws std::invalid_argument") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(offset_toward({0, 0}, {1, 0}, -0.1), std::invalid_argument);
  CHECK_THROWS_AS(offset_toward({0, 0}, {1, 0}, nan), std::invalid_argument);
  CHECK_THROWS_AS(offset_toward({nan, 0}, {1, 0}, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(offset_toward({0, 0}, {1, nan}, 1.0), std::invalid_argument);
}
