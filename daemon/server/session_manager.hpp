// The set of live sessions and the fan-out of frames and events to them (io thread only).
#pragma once

#include <memory>
#include <vector>

#include "daemon/server/frame_encoding.hpp"
#include "daemon/server/session.hpp"

namespace handd::server {

class SessionManager {
public:
    SessionManager();

    void add(std::shared_ptr<Session> session);
    bool remove(const Session& session); // false when it was not there
    std::size_t size() const { return live_; }

    // Asks every session whether it wants the frame now, before anything is encoded; then
    // gives each that does the frame's bytes for its contents, encoded once per publication
    // and mask for every shard (`encodings`); a session that needs its objects from the
    // mirror (Session::frameNeed) gets them from `objects`, the scene as of this frame. With a
    // batch, every write joins it and goes out in one flush at the end. Returns how many
    // sessions were given the frame.
    std::size_t fanOutFrame(const std::shared_ptr<const v1::Frame>& frame,
                            std::uint64_t publication, FrameEncodings& encodings,
                            const wire::ObjectMirror& objects, SendBatch* batch = nullptr);
    void fanOut(const wire::SharedBytes& message); // to every session past its handshake
    void closeAll(DisconnectReason why);
    // Session::goodbyeAfterQueued on each.
    void goodbyeAllAfterQueued(v1::GoodbyeReason reason, const std::string& text,
                               DisconnectReason why);
    // Sessions whose Goodbye is not yet written, and the EVERY_FRAME frames they still hold.
    struct Speaking {
        std::size_t sessions = 0;
        std::size_t frames_queued = 0;
        std::size_t open = 0; // sessions not yet closed (lingering ones too)
    };
    Speaking speaking() const;
    void lookAgainAll(); // Session::lookAgain on each
    // What the sessions want of the next frames: the earliest Session::wantsFrameAt of all
    // (kNoFrameWanted without sessions), and whether one wants every frame.
    struct Wants {
        std::int64_t earliest = Session::kNoFrameWanted;
        bool every_frame = false;
    };
    Wants wants() const;

private:
    // Runs `f` on every session. A session that ends meanwhile is removed at once from the
    // count but stays in sessions_ (null) until the pass is over, and alive (ended_), so
    // the pass needs no copy of the list.
    template <typename F> void forEach(F&& f);
    void compact();

    std::vector<std::shared_ptr<Session>> sessions_; // null: removed during a pass
    std::vector<std::shared_ptr<Session>> ended_;    // removed during the pass, kept alive
    std::size_t live_ = 0;
    int passes_ = 0; // passes running (a delivery can start another: a Goodbye's fan-out)
};

} // namespace handd::server
