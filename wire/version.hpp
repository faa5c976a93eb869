// The protocol version this tree speaks: the daemon's Welcome and every client's Hello.
#pragma once

#include <cstdint>

namespace handd::wire {

inline constexpr std::uint32_t kProtocolMajor = 1;
// Minor 1: sample staleness, device state and handedness, calibration replies; 2:
// Subscription.max_rate_hz, ServerStatus.frames_conflated; 3: HandModel.side, Params
// mu_over/tau/torsor, SensorFrame limit_reached/ft_reference_norm/also; 4: Subscription.paced,
// ClientMessage.frame_read; 5: Event.scene_changed; 6: ControlReply.retry_after_ms; 7: the
// tracker filter (Params tracker_*, PARAMETER_TRACKER_*, Frame.wrist: raw and filtered); 8:
// object deltas (Frame.objects_scope, objects_base_seq, ClientMessage.scene_request: a
// session whose Hello says 8 or more is sent only the objects that changed, older ones every
// object) (docs/protocol.md, Versioning, Object deltas); 9: two hands; 10: Hello.read_token,
// GOODBYE_REASON_UNAUTHORISED (docs/protocol.md, TLS and the read token). The Python client
// (clients/python) says the same minor.
inline constexpr std::uint32_t kProtocolMinor = 10;

} // namespace handd::wire
