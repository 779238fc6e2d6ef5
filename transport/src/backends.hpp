#pragma once
// Private: factory functions of the vendor backends, each defined in its own source file so
// that vendor headers stay inside one translation unit per vendor.
#include <memory>

#include "tacit/transport/transport.hpp"

namespace tacit::detail {

#ifdef TACIT_HAVE_CYCLONEDDS
std::unique_ptr<Transport> make_cyclonedds_transport(const TransportConfig& config,
                                                     const TransportContext& context);
#endif
#ifdef TACIT_HAVE_FASTDDS
std::unique_ptr<Transport> make_fastdds_transport(const TransportConfig& config,
                                                  const TransportContext& context);
#endif

}  // namespace tacit::detail
