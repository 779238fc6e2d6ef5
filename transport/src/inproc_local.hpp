#pragma once
// Private: the inproc backend's local channel (see inproc.hpp for its delivery rules).
#include <memory>

#include "tacit/transport/inproc.hpp"
#include "tacit/transport/local_channel.hpp"

namespace tacit::detail {

/// Validates `config` (validate_local_config, TransportError "inproc local channel: ...") and
/// opens a local channel on `bus`, which must outlive it.
std::unique_ptr<LocalChannel> make_inproc_local_channel(InprocBus& bus,
                                                        const LocalChannelConfig& config);

}  // namespace tacit::detail
