// Snapshot picture and the SVG writer.
#include <catch2/catch.hpp>
#include <cmath>

#include "tacit/soccer/snapshot_svg.hpp"
#include "tacit/soccer/svg.hpp"
#include "xml_check.hpp"

using namespace tacit;
using namespace tacit::soccer;

TEST_CASE("svg helpers escape text and format numbers portably") {
  REQUIRE(xml_escape("a<b>&\"c'") == "a&lt;b&gt;&amp;&quot;c&apos;");
  REQUIRE(svg_number(1.5) == "1.5");
  REQUIRE(svg_number(-2.0) == "-2");
  REQUIRE(svg_number(0.1234567) == "0.123");
  REQUIRE(svg_number(-0.0001) == "0");
  REQUIRE(svg_number(std::nan("")) == "0");
  SvgWriter w(10, 10);
  w.begin_group(R"(id="g")");
  w.comment("a -- b");
  w.text(1, 1, "x<y", 10, "start");
  const std::string doc = w.finish();  // closes the open group
  const auto tree = tacit::soccer::test::parse_xml(doc);
  REQUIRE(tacit::soccer::test::count_elements(tree, "g") == 1);
  REQUIRE(doc.find("x&lt;y") != std::string::npos);
}

TEST_CASE("snapshot_svg draws every element of the believed world and is well-formed") {
  SnapshotScene s;
  s.title = "robot 3 <event-elvd>";
  s.teammates = {{1, {{-4.0, 0.0}, 0.0}, "goalie", false, true},
                 {3, {{-1.0, 1.0}, 0.5}, "striker", true, true},
                 {5, {{-2.0, -1.0}, 0.0}, "libero", false, false}};
  s.opponents = {{{1.0, 0.5}, 3.0, {1.0, 0.5}, {0.0, 0.6}, 0.9},
                 {{2.0, -1.0}, 2.5, {2.0, -1.0}, {1.2, -0.4}, 0.4}};
  s.ball_valid = true;
  s.ball = {0.2, 0.1};
  s.nodes = {{0.5, 0.0}, {1.5, -0.2}};
  s.edges = {{{0.5, 0.0}, {1.0, -0.1}, {1.5, -0.2}}};
  s.delaunay_edges = {{{1.0, 0.5}, {2.0, -1.0}}};
  s.targets = {{{0.0, 0.0}, "striker"}};
  s.true_robots = {{{-1.05, 1.02}, 0.5}};
  s.true_ball = Vec2{0.25, 0.1};
  const std::string svg = snapshot_svg(s);
  const auto tree = tacit::soccer::test::parse_xml(svg);
  using tacit::soccer::test::count_elements;
  REQUIRE(count_elements(tree, "ellipse") == 2);   // one confocal ellipse per opponent
  REQUIRE(count_elements(tree, "polygon") == 2);   // one area-of-interest wedge per opponent
  REQUIRE(count_elements(tree, "polyline") == 2);  // one Voronoi edge + one Delaunay edge
  REQUIRE(svg.find("robot 3 &lt;event-elvd&gt;") != std::string::npos);
  REQUIRE(svg.find(">striker</text>") != std::string::npos);
  REQUIRE(svg.find(">libero</text>") != std::string::npos);
  REQUIRE(svg.find("#00d0e0") != std::string::npos);  // second focus marker
  REQUIRE(svg.find("#ff8c00") != std::string::npos);  // ball

  // Non-finite input still gives a valid document.
  SnapshotScene bad;
  bad.teammates = {{2, {{std::nan(""), 0.0}, std::nan("")}, "x", false, true}};
  bad.opponents = {{{std::nan(""), 0.0}, std::nan(""), {std::nan(""), 0.0}, {0.0, 0.0}, 1.0}};
  const std::string svg2 = snapshot_svg(bad);
  REQUIRE_NOTHROW(tacit::soccer::test::parse_xml(svg2));
  REQUIRE(svg2.find("nan") == std::string::npos);
}
