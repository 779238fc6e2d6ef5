#include <string>

#include "backends.hpp"
#include "tacit/transport/inproc.hpp"
#include "tacit/transport/transport.hpp"

namespace tacit {

const std::vector<std::string>& known_transport_backends() {
  static const std::vector<std::string> names{"cyclonedds", "fastdds", "inproc"};
  return names;
}

std::unique_ptr<Transport> make_transport(const TransportConfig& config,
                                          const TransportContext& context) {
  if (context.clock == nullptr) throw TransportError("make_transport: no clock given");
  const std::string& name = config.backend;
  if (name == "inproc") return make_inproc_transport(config, context);
  if (name == "cyclonedds") {
#ifdef TACIT_HAVE_CYCLONEDDS
    return detail::make_cyclonedds_transport(config, context);
#else
    throw TransportError("transport 'cyclonedds' is not built into this binary "
                         "(configure with -DTACIT_WITH_CYCLONEDDS=ON)");
#endif
  }
  if (name == "fastdds") {
#ifdef TACIT_HAVE_FASTDDS
    return detail::make_fastdds_transport(config, context);
#else
    throw TransportError("transport 'fastdds' is not built into this binary "
                         "(configure with -DTACIT_WITH_FASTDDS=ON)");
#endif
  }
  std::string known;
  for (const auto& k : known_transport_backends()) known += (known.empty() ? "" : ", ") + k;
  throw TransportError("unknown transport '" + name + "' (known: " + known + ")");
}

}  // namespace tacit
