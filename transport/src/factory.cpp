#include <arpa/inet.h>

#include <fstream>
#include <sstream>
#include <string>

#include "backends.hpp"
#include "tacit/transport/inproc.hpp"
#include "tacit/transport/transport.hpp"

namespace tacit {

namespace detail {

bool is_ipv4_address(const std::string& text) {
  in_addr addr{};
  return inet_pton(AF_INET, text.c_str(), &addr) == 1;
}

void validate_dds_config(const TransportConfig& config, const char* backend) {
  const std::string who = std::string(backend) + " transport: ";
  if (config.domain_id > kMaxDdsDomainId)
    throw TransportError(who + "domain_id " + std::to_string(config.domain_id) +
                         " out of range (0.." + std::to_string(kMaxDdsDomainId) +
                         ", the RTPS port mapping does not fit higher ids)");
  if (!is_ipv4_address(config.interface_address))
    throw TransportError(who + "interface_address '" + config.interface_address +
                         "' is not an IPv4 address (dotted quad, e.g. 127.0.0.1)");
  for (const auto& peer : config.peers) {
    if (!is_ipv4_address(peer))
      throw TransportError(who + "peer '" + peer +
                           "' is not an IPv4 address (dotted quad, no port)");
  }
}

void validate_channel_config(const ChannelConfig& config, const char* backend) {
  const std::string who = std::string(backend) + " channel: ";
  if (config.topic.empty()) throw TransportError(who + "empty topic name");
  if (config.topic.size() > 200)
    throw TransportError(who + "topic name longer than 200 characters");
  for (const char c : config.topic) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '/';
    if (!ok)
      throw TransportError(who + "topic '" + config.topic +
                           "' has a character outside [A-Za-z0-9_/]");
  }
  if (config.qos.history_depth < 1 || config.qos.history_depth > 10000)
    throw TransportError(who + "qos.history_depth " + std::to_string(config.qos.history_depth) +
                         " out of range (1..10000)");
  if (config.qos.inbox_capacity < 1) throw TransportError(who + "qos.inbox_capacity must be >= 1");
}

std::string read_vendor_file(const std::string& path, const char* backend) {
  const std::string who = std::string(backend) + " transport: ";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TransportError(who + "cannot open vendor_xml '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw TransportError(who + "cannot read vendor_xml '" + path + "'");
  std::string content = text.str();
  if (content.find_first_not_of(" \t\r\n") == std::string::npos)
    throw TransportError(who + "vendor_xml '" + path + "' is empty");
  return content;
}

}  // namespace detail

std::unique_ptr<LocalChannel> Transport::open_local(const LocalChannelConfig&) {
  throw TransportError("local topics not supported by backend " + backend_name());
}

const std::vector<std::string>& known_transport_backends() {
  static const std::vector<std::string> names{"cyclonedds", "fastdds", "inproc", "spl-udp"};
  return names;
}

std::unique_ptr<Transport> make_transport(const TransportConfig& config,
                                          const TransportContext& context) {
  if (context.clock == nullptr) throw TransportError("make_transport: no clock given");
  const std::string& name = config.backend;
  if (name == "inproc") return make_inproc_transport(config, context);
  if (name == "spl-udp") return detail::make_spl_udp_transport(config, context);
  if (name == "cyclonedds") {
#ifdef TACIT_HAVE_CYCLONEDDS
    return detail::make_cyclonedds_transport(config, context);
#else
    throw TransportError(
        "transport 'cyclonedds' is not built into this binary "
        "(configure with -DTACIT_WITH_CYCLONEDDS=ON)");
#endif
  }
  if (name == "fastdds") {
#ifdef TACIT_HAVE_FASTDDS
    return detail::make_fastdds_transport(config, context);
#else
    throw TransportError(
        "transport 'fastdds' is not built into this binary "
        "(configure with -DTACIT_WITH_FASTDDS=ON)");
#endif
  }
  std::string known;
  for (const auto& k : known_transport_backends()) known += (known.empty() ? "" : ", ") + k;
  throw TransportError("unknown transport '" + name + "' (known: " + known + ")");
}

}  // namespace tacit
