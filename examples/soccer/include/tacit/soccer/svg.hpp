#pragma once
// A minimal SVG 1.1 writer (no library needed for the two pictures tacit draws). Coordinates are
// SVG user units; callers map their own coordinates. Text is XML-escaped; numbers are written
// with up to 3 decimals in the "C" locale so output is identical on every machine.
#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace tacit::soccer {

/// "&", "<", ">", '"' and "'" replaced by their XML entities.
std::string xml_escape(std::string_view text);

/// A number with at most `decimals` decimals, trailing zeros removed ("1.5", "-2", "0.125").
std::string svg_number(double value, int decimals = 3);

/// A "nice" axis tick step (1, 2 or 5 times a power of ten) giving about `target` ticks up to
/// `max` (the charts of report.cpp and sweep.cpp).
double nice_tick_step(double max, int target);

/// The colours of the charts' series, one per mode, in order.
inline constexpr std::array<const char*, 8> kSeriesPalette = {
    "#4e79a7", "#f28e2b", "#59a14f", "#e15759", "#76b7b2", "#edc948", "#b07aa1", "#9c755f"};

class SvgWriter {
 public:
  /// Starts a document of width x height user units (also the viewBox), with a white background.
  SvgWriter(double width, double height);

  struct Point {
    double x = 0.0;
    double y = 0.0;
  };

  /// Every `style` argument is raw SVG presentation attributes, e.g. R"(stroke="black")".
  void line(double x1, double y1, double x2, double y2, std::string_view style);
  void rect(double x, double y, double w, double h, std::string_view style);
  void circle(double cx, double cy, double r, std::string_view style);
  /// Ellipse centred at (cx, cy), radii rx, ry, rotated by `degrees` (SVG convention: clockwise
  /// on screen, because y points down).
  void ellipse(double cx, double cy, double rx, double ry, double degrees, std::string_view style);
  void polyline(const std::vector<Point>& points, std::string_view style);
  void polygon(const std::vector<Point>& points, std::string_view style);
  /// `anchor`: "start", "middle" or "end".
  void text(double x, double y, std::string_view content, double size, std::string_view anchor,
            std::string_view style = "");
  void begin_group(std::string_view attributes);
  void end_group();
  void comment(std::string_view text);

  /// The finished document (closes the root element; further calls are not allowed).
  std::string finish();

 private:
  std::string out_;
  int open_groups_ = 0;
};

}  // namespace tacit::soccer
