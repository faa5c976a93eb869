// Flock protocol tables: examine reply lengths.
#include "drivers/flock/flock_protocol.hpp"

namespace handd::drivers::flock {

std::optional<std::size_t> examineReplyBytes(std::uint8_t param) {
    switch (param) {
    case 0:  // status
    case 1:  // software revision
    case 2:  // crystal speed
    case 3:  // position scaling
    case 4:  // filter
    case 6:  // rate count
    case 7:  // rate
    case 16: // expanded error
    case 22: // hemisphere
    case 25:
    case 26:
    case 27: // serial numbers
        return 2;
    case 10: // error code
    case 19: // FBB address mode
    case 35: // group mode
        return 1;
    case 15: // model id
        return 10;
    case kParamSystemStatus:
        return kSystemStatusBytes;
    default:
        return std::nullopt;
    }
}

} // namespace handd::drivers::flock
