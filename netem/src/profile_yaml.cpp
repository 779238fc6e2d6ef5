// YAML -> ShaperProfile. Strict: unknown keys, duplicate keys, wrong types and out-of-range values
// are errors with file, line, key path and reason.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <initializer_list>
#include <limits>
#include <set>
#include <string>

#include "tacit/netem/profile.hpp"
#include "tacit/transport/bounded_file.hpp"

namespace tacit {

namespace {

/// Largest profile file load_shaper_profile reads (the repository's are about 1 KiB).
constexpr std::size_t kMaxShaperProfileBytes = 1 << 20;

const char* kind_of(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return "a scalar";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Undefined:
      return "nothing";
  }
  return "something else";
}

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

class Reader {
 public:
  explicit Reader(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key,
                         const std::string& reason) const {
    const int line = at.IsDefined() ? at.Mark().line + 1 : 0;
    throw ShaperProfileError(origin_, line < 0 ? 0 : line, key, reason);
  }

  /// Requires `node` to be a map whose keys are all in `allowed` and unique; returns nothing but
  /// throws at the first offending key.
  void require_map(const YAML::Node& node, const std::string& path,
                   std::initializer_list<const char*> allowed) const {
    if (!node.IsMap()) fail(node, path, std::string("expected a map, got ") + kind_of(node));
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) fail(it->first, path, "map keys must be plain names");
      const std::string key = it->first.Scalar();
      bool known = false;
      for (const char* a : allowed) known = known || key == a;
      if (!known) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(it->first, join(path, key), "unknown key (allowed here: " + list + ")");
      }
      if (!seen.insert(key).second) fail(it->first, join(path, key), "duplicate key");
    }
  }

  /// The value node of `key` in map `node`, or an undefined node.
  static YAML::Node child(const YAML::Node& node, const std::string& key) {
    for (auto it = node.begin(); it != node.end(); ++it)
      if (it->first.Scalar() == key) return it->second;
    return YAML::Node(YAML::NodeType::Undefined);
  }

  void require_scalar(const YAML::Node& v, const std::string& key, const char* what) const {
    if (!v.IsScalar()) fail(v, key, std::string("expected ") + what + ", got " + kind_of(v));
  }

  double number(const YAML::Node& v, const std::string& key) const {
    require_scalar(v, key, "a number");
    double out = 0.0;
    if (!YAML::convert<double>::decode(v, out))
      fail(v, key, "expected a number, got '" + v.Scalar() + "'");
    if (!std::isfinite(out)) fail(v, key, "expected a finite number, got '" + v.Scalar() + "'");
    return out;
  }

  double probability(const YAML::Node& v, const std::string& key) const {
    const double p = number(v, key);
    if (p < 0.0 || p > 1.0)
      fail(v, key, "probability " + v.Scalar() + " is outside [0, 1] (write 0.05, not 5 %)");
    return p;
  }

  long long integer(const YAML::Node& v, const std::string& key, long long lo, long long hi) const {
    require_scalar(v, key, "an integer");
    long long out = 0;
    if (!YAML::convert<long long>::decode(v, out))
      fail(v, key, "expected an integer, got '" + v.Scalar() + "'");
    if (out < lo || out > hi)
      fail(v, key,
           "value " + v.Scalar() + " is outside [" + std::to_string(lo) + ", " +
               std::to_string(hi) + "]");
    return out;
  }

  bool boolean(const YAML::Node& v, const std::string& key) const {
    require_scalar(v, key, "true or false");
    bool out = false;
    if (!YAML::convert<bool>::decode(v, out))
      fail(v, key, "expected true or false, got '" + v.Scalar() + "'");
    return out;
  }

  /// Milliseconds (>= 0, at most one hour) -> nanoseconds.
  TimeNs millis(const YAML::Node& v, const std::string& key) const {
    const double ms = number(v, key);
    if (ms < 0.0) fail(v, key, "a time must not be negative, got " + v.Scalar());
    if (ms > 3'600'000.0) fail(v, key, "a time must be at most 3600000 ms (one hour)");
    return static_cast<TimeNs>(std::llround(ms * 1e6));
  }

  template <typename Enum>
  Enum choice(const YAML::Node& v, const std::string& key,
              std::initializer_list<std::pair<const char*, Enum>> options) const {
    require_scalar(v, key, "a name");
    std::string list;
    for (const auto& [name, value] : options) {
      if (v.Scalar() == name) return value;
      list += (list.empty() ? "" : ", ") + std::string(name);
    }
    fail(v, key, "unknown value '" + v.Scalar() + "' (one of: " + list + ")");
  }

  LossParams loss(const YAML::Node& node, const std::string& path) const {
    require_map(node, path,
                {"model", "side", "probability", "p", "r", "one_minus_h", "one_minus_k", "p13",
                 "p31", "p32", "p23", "p14"});
    LossParams out;
    if (auto m = child(node, "model"); m.IsDefined())
      out.model = choice<LossModel>(m, join(path, "model"),
                                    {{"none", LossModel::none},
                                     {"bernoulli", LossModel::bernoulli},
                                     {"gilbert_elliott", LossModel::gilbert_elliott},
                                     {"four_state", LossModel::four_state}});
    if (auto s = child(node, "side"); s.IsDefined())
      out.side = choice<LossSide>(s, join(path, "side"),
                                  {{"receiver", LossSide::receiver}, {"sender", LossSide::sender}});

    // Only the keys of the chosen model are allowed: a stray key is a typo or a wrong model.
    auto allowed_for_model = [&](const std::string& key) {
      if (key == "model" || key == "side") return true;
      switch (out.model) {
        case LossModel::none:
          return false;
        case LossModel::bernoulli:
          return key == "probability";
        case LossModel::gilbert_elliott:
          return key == "p" || key == "r" || key == "one_minus_h" || key == "one_minus_k";
        case LossModel::four_state:
          return key == "p13" || key == "p31" || key == "p32" || key == "p23" || key == "p14";
      }
      return false;
    };
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (!allowed_for_model(key))
        fail(it->first, join(path, key),
             std::string("not a parameter of loss model '") + to_string(out.model) + "'");
    }

    auto prob = [&](const char* key, double& field) {
      if (auto v = child(node, key); v.IsDefined()) field = probability(v, join(path, key));
    };
    switch (out.model) {
      case LossModel::none:
        break;
      case LossModel::bernoulli:
        if (!child(node, "probability").IsDefined())
          fail(node, join(path, "probability"), "model 'bernoulli' needs a probability");
        prob("probability", out.probability);
        break;
      case LossModel::gilbert_elliott:
        if (!child(node, "p").IsDefined())
          fail(node, join(path, "p"), "model 'gilbert_elliott' needs p (P(good->bad))");
        prob("p", out.gilbert_elliott.p);
        prob("r", out.gilbert_elliott.r);
        prob("one_minus_h", out.gilbert_elliott.one_minus_h);
        prob("one_minus_k", out.gilbert_elliott.one_minus_k);
        break;
      case LossModel::four_state: {
        if (!child(node, "p13").IsDefined())
          fail(node, join(path, "p13"), "model 'four_state' needs p13");
        auto& fs = out.four_state;
        prob("p13", fs.p13);
        fs.p31 = 1.0 - fs.p13;  // netem's default when p31 is not given
        prob("p31", fs.p31);
        prob("p32", fs.p32);
        prob("p23", fs.p23);
        prob("p14", fs.p14);
        if (fs.p13 + fs.p14 > 1.0 + 1e-12)
          fail(node, join(path, "p14"), "p13 + p14 must not exceed 1 (both leave state 1)");
        if (fs.p31 + fs.p32 > 1.0 + 1e-12)
          fail(node, join(path, "p32"), "p31 + p32 must not exceed 1 (both leave state 3)");
        break;
      }
    }
    return out;
  }

  DelayParams delay(const YAML::Node& node, const std::string& path) const {
    require_map(node, path,
                {"constant_ms", "jitter_ms", "distribution", "pareto_shape", "reorder"});
    DelayParams out;
    if (auto v = child(node, "constant_ms"); v.IsDefined())
      out.constant_ns = millis(v, join(path, "constant_ms"));
    if (auto v = child(node, "jitter_ms"); v.IsDefined())
      out.jitter_ns = millis(v, join(path, "jitter_ms"));
    if (auto v = child(node, "distribution"); v.IsDefined())
      out.distribution =
          choice<DelayDistribution>(v, join(path, "distribution"),
                                    {{"uniform", DelayDistribution::uniform},
                                     {"normal", DelayDistribution::normal},
                                     {"pareto", DelayDistribution::pareto},
                                     {"paretonormal", DelayDistribution::paretonormal}});
    if (auto v = child(node, "pareto_shape"); v.IsDefined()) {
      out.pareto_shape = number(v, join(path, "pareto_shape"));
      if (out.pareto_shape <= 2.0)
        fail(v, join(path, "pareto_shape"),
             "shape must be > 2 (finite variance), got " + v.Scalar());
    }
    if (auto v = child(node, "reorder"); v.IsDefined())
      out.reorder = boolean(v, join(path, "reorder"));
    return out;
  }

  std::vector<PartitionLink> partitions(const YAML::Node& node, const std::string& path) const {
    if (node.IsNull()) return {};
    if (!node.IsSequence()) fail(node, path, std::string("expected a list, got ") + kind_of(node));
    std::vector<PartitionLink> out;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const YAML::Node item = node[i];
      const std::string at = path + "[" + std::to_string(i) + "]";
      require_map(item, at, {"from", "to", "both_ways"});
      const YAML::Node from = child(item, "from"), to = child(item, "to");
      if (!from.IsDefined()) fail(item, join(at, "from"), "missing (the robot that is not heard)");
      if (!to.IsDefined()) fail(item, join(at, "to"), "missing (the robot that does not hear)");
      PartitionLink link;
      link.from = static_cast<std::uint16_t>(integer(from, join(at, "from"), 0, 65535));
      link.to = static_cast<std::uint16_t>(integer(to, join(at, "to"), 0, 65535));
      if (link.from == link.to) fail(item, at, "a robot cannot be partitioned from itself");
      bool both = false;
      if (auto b = child(item, "both_ways"); b.IsDefined())
        both = boolean(b, join(at, "both_ways"));
      out.push_back(link);
      if (both) out.push_back(PartitionLink{link.to, link.from});
    }
    return out;
  }

  ShaperPhase phase(const YAML::Node& node, const std::string& path) const {
    require_map(node, path,
                {"start_s", "name", "loss", "delay", "duplicate", "corrupt", "partitions"});
    ShaperPhase out;
    const YAML::Node start = child(node, "start_s");
    if (!start.IsDefined()) fail(node, join(path, "start_s"), "every phase needs start_s");
    const double s = number(start, join(path, "start_s"));
    if (s < 0.0) fail(start, join(path, "start_s"), "must not be negative");
    if (s > 1e7) fail(start, join(path, "start_s"), "must be at most 1e7 s");
    out.start_ns = static_cast<TimeNs>(std::llround(s * 1e9));
    if (auto v = child(node, "name"); v.IsDefined()) {
      require_scalar(v, join(path, "name"), "a name");
      out.name = v.Scalar();
    }
    if (auto v = child(node, "loss"); v.IsDefined()) out.loss = loss(v, join(path, "loss"));
    if (auto v = child(node, "delay"); v.IsDefined()) out.delay = delay(v, join(path, "delay"));
    if (auto v = child(node, "duplicate"); v.IsDefined())
      out.duplicate_probability = probability(v, join(path, "duplicate"));
    if (auto v = child(node, "corrupt"); v.IsDefined())
      out.corrupt_probability = probability(v, join(path, "corrupt"));
    if (auto v = child(node, "partitions"); v.IsDefined())
      out.partitions = partitions(v, join(path, "partitions"));
    return out;
  }

  ShaperProfile profile(const YAML::Node& root) const {
    ShaperProfile out;
    if (root.IsNull() || !root.IsDefined()) return out;  // empty document: all defaults
    require_map(root, "",
                {"budget", "size", "rate", "queue_limit", "loss", "delay", "duplicate", "corrupt",
                 "partitions", "phases"});
    if (auto n = child(root, "budget"); n.IsDefined()) {
      require_map(n, "budget", {"enabled", "packets"});
      if (auto v = child(n, "enabled"); v.IsDefined())
        out.budget.enabled = boolean(v, "budget.enabled");
      if (auto v = child(n, "packets"); v.IsDefined())
        out.budget.packets =
            static_cast<std::uint64_t>(integer(v, "budget.packets", 0, 1'000'000'000));
    }
    if (auto n = child(root, "size"); n.IsDefined()) {
      require_map(n, "size", {"limit_bytes", "oversize"});
      if (auto v = child(n, "limit_bytes"); v.IsDefined())
        out.size.limit_bytes = static_cast<std::size_t>(
            integer(v, "size.limit_bytes", 1, static_cast<long long>(kMaxTeamPayload)));
      if (auto v = child(n, "oversize"); v.IsDefined())
        out.size.oversize = choice<OversizePolicy>(
            v, "size.oversize",
            {{"refuse", OversizePolicy::refuse}, {"truncate", OversizePolicy::truncate}});
    }
    if (auto n = child(root, "rate"); n.IsDefined()) {
      require_map(n, "rate", {"bytes_per_second", "overhead_bytes"});
      if (auto v = child(n, "bytes_per_second"); v.IsDefined())
        out.rate.bytes_per_second =
            static_cast<std::uint64_t>(integer(v, "rate.bytes_per_second", 0, 1'000'000'000'000LL));
      if (auto v = child(n, "overhead_bytes"); v.IsDefined())
        out.rate.overhead_bytes =
            static_cast<std::uint32_t>(integer(v, "rate.overhead_bytes", 0, 65535));
    }
    if (auto v = child(root, "queue_limit"); v.IsDefined())
      out.queue_limit = static_cast<std::size_t>(integer(v, "queue_limit", 1, 1'000'000));
    if (auto v = child(root, "loss"); v.IsDefined()) out.impairments.loss = loss(v, "loss");
    if (auto v = child(root, "delay"); v.IsDefined()) out.impairments.delay = delay(v, "delay");
    if (auto v = child(root, "duplicate"); v.IsDefined())
      out.impairments.duplicate_probability = probability(v, "duplicate");
    if (auto v = child(root, "corrupt"); v.IsDefined())
      out.impairments.corrupt_probability = probability(v, "corrupt");
    if (auto v = child(root, "partitions"); v.IsDefined())
      out.impairments.partitions = partitions(v, "partitions");
    if (auto n = child(root, "phases"); n.IsDefined()) {
      if (!n.IsSequence()) fail(n, "phases", std::string("expected a list, got ") + kind_of(n));
      for (std::size_t i = 0; i < n.size(); ++i) {
        const std::string at = "phases[" + std::to_string(i) + "]";
        out.phases.push_back(phase(n[i], at));
        if (i > 0 && out.phases[i].start_ns <= out.phases[i - 1].start_ns)
          fail(child(n[i], "start_s"), at + ".start_s",
               "phases must start at strictly increasing times");
      }
    }
    return out;
  }

 private:
  std::string origin_;
};

}  // namespace

ShaperProfile parse_shaper_profile(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ShaperProfileError(origin, e.mark.line + 1, "", "YAML syntax error: " + e.msg);
  }
  ShaperProfile profile;
  try {
    profile = Reader(origin).profile(root);
  } catch (const YAML::Exception& e) {  // defensive: yaml-cpp accessors should not throw here
    throw ShaperProfileError(origin, e.mark.line + 1, "", "YAML error: " + e.msg);
  }
  validate_shaper_profile(profile, origin);
  return profile;
}

ShaperProfile load_shaper_profile(const std::string& path) {
  try {
    return parse_shaper_profile(read_bounded_file(path, kMaxShaperProfileBytes), path);
  } catch (const BoundedFileError& e) {
    throw ShaperProfileError(path, 0, "", e.what());
  }
}

}  // namespace tacit
