// What a session needs from its shard besides the state every shard shares.
#pragma once

#include <cstdint>

#include "daemon/server/disconnect_reason.hpp"
#include "daemon/server/server_state.hpp"
#include "wire/object_mirror.hpp"

namespace handd::server {

class Session;

// The shard (daemon/server/shard.hpp) is the one implementation; abstract so that a session
// sees only these, not the shard's thread and hand-off.
class SessionContext {
public:
    explicit SessionContext(ServerState& state)
        : state_(state) {}

    ServerState& state() const { return state_; }
    // A session starts streaming: the seq of the newest frame the loop has handed to this
    // shard (0: none yet), after which every frame is owed to it, lost ones included; and
    // from then on the io thread is woken for every frame until its sessions say otherwise
    // (both at once, so that no frame after the mark is skipped).
    virtual std::uint64_t streamFrom() = 0;
    // The io thread is woken for the next frames whatever the sessions said: one of them may
    // want a frame sooner (an Asio write began, after which it looks at the newest).
    virtual void wakeForFrames() = 0;
    // Whether display-rate schedules go in groups (RateSchedule): none of this shard's
    // sessions wants every frame, so grouping saves wake-ups of the io thread.
    virtual bool groupsRates() const = 0;
    // The session closed: the shard lets it go and counts why.
    virtual void sessionEnded(Session& session, DisconnectReason reason) = 0;
    // The scene's objects as of the frame being fanned out (the last one the io thread took).
    virtual const wire::ObjectMirror& objects() const = 0;
    // That frame with its objects from objects(), changed after `base` (0: all), not kept
    // for other sessions (the fan-out shares them through FrameEncodings::getObjects).
    wire::SharedBytes objectsFrame(const v1::Frame& frame, ContentMask contents,
                                   std::uint64_t base) {
        return state_.encodings.getObjects(0, frame, contents, objects(), base);
    }

protected:
    ~SessionContext() = default;

private:
    ServerState& state_;
};

} // namespace handd::server
