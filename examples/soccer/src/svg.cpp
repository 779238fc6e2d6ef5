#include "tacit/soccer/svg.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace tacit::soccer {

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string svg_number(double value, int decimals) {
  if (!std::isfinite(value)) return "0";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

double nice_tick_step(double max, int target) {
  const double raw = max / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double nice = f <= 1.0 ? 1.0 : f <= 2.0 ? 2.0 : f <= 5.0 ? 5.0 : 10.0;
  return nice * mag;
}

namespace {
std::string n(double v) {
  return svg_number(v);
}
}  // namespace

SvgWriter::SvgWriter(double width, double height) {
  out_ = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out_ += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + n(width) +
          "\" height=\"" + n(height) + "\" viewBox=\"0 0 " + n(width) + " " + n(height) +
          "\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n";
  rect(0, 0, width, height, R"(fill="white")");
}

void SvgWriter::line(double x1, double y1, double x2, double y2, std::string_view style) {
  out_ += "<line x1=\"" + n(x1) + "\" y1=\"" + n(y1) + "\" x2=\"" + n(x2) + "\" y2=\"" + n(y2) +
          "\" " + std::string(style) + "/>\n";
}

void SvgWriter::rect(double x, double y, double w, double h, std::string_view style) {
  out_ += "<rect x=\"" + n(x) + "\" y=\"" + n(y) + "\" width=\"" + n(std::max(0.0, w)) +
          "\" height=\"" + n(std::max(0.0, h)) + "\" " + std::string(style) + "/>\n";
}

void SvgWriter::circle(double cx, double cy, double r, std::string_view style) {
  out_ += "<circle cx=\"" + n(cx) + "\" cy=\"" + n(cy) + "\" r=\"" + n(std::max(0.0, r)) + "\" " +
          std::string(style) + "/>\n";
}

void SvgWriter::ellipse(double cx, double cy, double rx, double ry, double degrees,
                        std::string_view style) {
  out_ += "<ellipse cx=\"0\" cy=\"0\" rx=\"" + n(std::max(0.0, rx)) + "\" ry=\"" +
          n(std::max(0.0, ry)) + "\" transform=\"translate(" + n(cx) + " " + n(cy) + ") rotate(" +
          n(degrees) + ")\" " + std::string(style) + "/>\n";
}

static std::string points_attr(const std::vector<SvgWriter::Point>& points) {
  std::string s;
  for (const auto& p : points) {
    if (!s.empty()) s += ' ';
    s += n(p.x) + "," + n(p.y);
  }
  return s;
}

void SvgWriter::polyline(const std::vector<Point>& points, std::string_view style) {
  if (points.size() < 2) return;
  out_ += "<polyline points=\"" + points_attr(points) + "\" fill=\"none\" " + std::string(style) +
          "/>\n";
}

void SvgWriter::polygon(const std::vector<Point>& points, std::string_view style) {
  if (points.size() < 3) return;
  out_ += "<polygon points=\"" + points_attr(points) + "\" " + std::string(style) + "/>\n";
}

void SvgWriter::text(double x, double y, std::string_view content, double size,
                     std::string_view anchor, std::string_view style) {
  out_ += "<text x=\"" + n(x) + "\" y=\"" + n(y) + "\" font-size=\"" + n(size) +
          "\" text-anchor=\"" + std::string(anchor) + "\" " + std::string(style) + ">" +
          xml_escape(content) + "</text>\n";
}

void SvgWriter::begin_group(std::string_view attributes) {
  out_ += "<g " + std::string(attributes) + ">\n";
  ++open_groups_;
}

void SvgWriter::end_group() {
  if (open_groups_ == 0) throw std::logic_error("SvgWriter::end_group: no open group");
  out_ += "</g>\n";
  --open_groups_;
}

void SvgWriter::comment(std::string_view text) {
  std::string t(text);
  // "--" is not allowed inside an XML comment.
  for (std::size_t i = t.find("--"); i != std::string::npos; i = t.find("--"))
    t.replace(i, 2, "- ");
  out_ += "<!-- " + t + " -->\n";
}

std::string SvgWriter::finish() {
  while (open_groups_ > 0) end_group();
  out_ += "</svg>\n";
  return std::move(out_);
}

}  // namespace tacit::soccer
