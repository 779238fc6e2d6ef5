#include "tacit/transport/status.hpp"

namespace tacit {

const char* to_string(TransportStatus s) {
  switch (s) {
    case TransportStatus::ok: return "ok";
    case TransportStatus::invalid_argument: return "invalid_argument";
    case TransportStatus::payload_too_large: return "payload_too_large";
    case TransportStatus::over_budget: return "over_budget";
    case TransportStatus::queue_full: return "queue_full";
    case TransportStatus::closed: return "closed";
    case TransportStatus::backend_error: return "backend_error";
  }
  return "unknown";
}

}  // namespace tacit
