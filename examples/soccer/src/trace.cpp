#include "tacit/soccer/trace.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "tacit/core/roles.hpp"

namespace tacit::soccer {
namespace {

void append_number(std::string& s, double v) {
  if (!std::isfinite(v)) {
    s += "null";
    return;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  s += buf;
}

void append_vec(std::string& s, Vec2 v) {
  s += '[';
  append_number(s, v.x);
  s += ',';
  append_number(s, v.y);
  s += ']';
}

}  // namespace

const char* to_string(GameState state) {
  switch (state) {
    case GameState::initial:
      return "initial";
    case GameState::ready:
      return "ready";
    case GameState::set:
      return "set";
    case GameState::playing:
      return "playing";
    case GameState::finished:
      return "finished";
  }
  return "invalid";
}

TraceWriter::TraceWriter(const std::string& path) : path_(path), out_(path, std::ios::trunc) {
  if (!out_) throw std::runtime_error("trace: cannot open '" + path + "' for writing");
  line_.reserve(1024);
}

void TraceWriter::write(double time, GameState state, Vec2 true_ball,
                        std::span<const TraceRobot> robots) {
  line_.clear();
  line_ += "{\"t\":";
  append_number(line_, time);
  line_ += ",\"state\":\"";
  line_ += to_string(state);
  line_ += "\",\"ball\":";
  append_vec(line_, true_ball);
  line_ += ",\"robots\":[";
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const TraceRobot& r = robots[i];
    if (i) line_ += ',';
    line_ += "{\"n\":" + std::to_string(r.number) + ",\"role\":\"";
    const auto role = role_from_id(r.role);
    line_ += role ? std::string(tacit::to_string(*role)) : std::string("none");
    line_ += "\",\"pose\":[";
    append_number(line_, r.pose.position.x);
    line_ += ',';
    append_number(line_, r.pose.position.y);
    line_ += ',';
    append_number(line_, r.pose.heading);
    line_ += "],\"target\":";
    append_vec(line_, r.target);
    line_ += ",\"status\":\"";
    line_ += to_string(r.status);
    line_ += "\",\"pose_err\":";
    append_number(line_, r.pose_error);
    line_ += ",\"heading_err\":";
    append_number(line_, r.heading_error);
    line_ += ",\"ball_err\":";
    if (r.ball_error) {
      append_number(line_, *r.ball_error);
    } else {
      line_ += "null";
    }
    line_ += '}';
  }
  line_ += "]}\n";
  out_ << line_;
  if (!out_) throw std::runtime_error("trace: write to '" + path_ + "' failed");
  ++lines_;
}

void TraceWriter::close() {
  if (!out_.is_open()) return;
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok) throw std::runtime_error("trace: flushing '" + path_ + "' failed");
}

}  // namespace tacit::soccer
