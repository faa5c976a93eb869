// One client connection, its object deltas: which bytes of a frame it needs, SceneRequest.
#include "daemon/log/log.hpp"
#include "daemon/server/session.hpp"

namespace handd::server {

Session::FrameNeed Session::frameNeed(const v1::Frame& frame) const {
    if ((sub_.contents & (1u << v1::CONTENT_OBJECTS)) == 0 ||
        frame.objects_scope() != v1::OBJECTS_SCOPE_CHANGED)
        return {}; // no objects, or the frame lists every one: the same bytes for everyone
    if (!deltas_ || last_frame_seq_ == 0 || scene_requested_)
        return {true, 0};
    if (frame.objects_base_seq() == last_frame_seq_)
        return {}; // it had the frame before: the loop's delta is its own
    return {true, last_frame_seq_};
}

void Session::frameGiven(std::uint64_t seq) {
    last_frame_seq_ = seq;
    scene_requested_ = false;
}

// A flag, not a queue: however many come, the next frame given is the one with every object,
// and the frames after it deltas again. So a storm of them costs at most one such frame per
// frame sent, made once per publication and contents for every session that asked.
void Session::onSceneRequest() {
    server_.counters.scene_requests.fetch_add(1, std::memory_order_relaxed);
    if (!deltas_) // its frames list every object already
        return;
    if (!scene_requested_)
        log::server().debug("client {} ({}): scene requested", id_, peer_);
    scene_requested_ = true;
}

void Session::encodeHeldNow(const v1::Frame& frame) {
    if (latest_->encoded())
        return;
    const FrameNeed need = frameNeed(frame);
    if (!need.objects)
        return; // the frame's own bytes do not depend on the mirror: encoded when it goes
    if (!latest_->attach(shard_.objectsFrame(frame, sub_.contents, need.base)))
        server_.counters.frames_dropped.fetch_add(1, std::memory_order_relaxed);
}

} // namespace handd::server
