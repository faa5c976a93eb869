// The scene's objects as the frames tell them: whole (COMPLETE) or what changed (CHANGED).
#pragma once

#include <cstdint>
#include <unordered_map>

#include "handd/v1/handd.pb.h"

namespace handd::client {

// Whether the frames of `subscription` carry Frame.objects (its contents are empty, all, or
// name CONTENT_OBJECTS).
bool carriesObjects(const v1::Subscription& subscription);

// Every object of the daemon's scene (pose, increments, grasp), kept from the frames of one
// session (protocol minor 8, docs/protocol.md, "Object deltas"). A frame whose objects_scope is
// COMPLETE, or UNSPECIFIED (a daemon before minor 8, whose every frame lists every object),
// replaces the table; a CHANGED frame updates the objects it lists, and only when its
// objects_base_seq is the seq of the frame applied last: otherwise a change was missed, the
// table is no longer current, and CHANGED frames are not applied until the next COMPLETE one
// (which a client asks for with a SceneRequest; Client does so by itself).
//
// The Client keeps one (Client::scene()); a reader of a recording keeps its own and hands it
// every recorded frame in order (handlog play and convert, handview --replay do).
class KeptScene {
public:
    enum class Update {
        Replaced, // COMPLETE (or UNSPECIFIED): the frame's objects are the whole scene
        Applied,  // CHANGED, on the frame applied last: its objects updated, the rest unchanged
        Lost,     // CHANGED on another frame (or naming an object the table lacks): no longer
                  // current from this frame on; the caller should ask for the whole scene
        Waiting,  // CHANGED while not current: not applied, waiting for a COMPLETE frame
    };

    // One frame, in the order they were received.
    Update apply(const v1::Frame& frame);
    // Forget everything (a new session): not current until a COMPLETE frame.
    void clear();
    // Not current from now on, the objects kept (a frame was lost unread): a CHANGED frame is
    // then Waiting, and the next COMPLETE one makes the table current again.
    void invalidate() { current_ = false; }

    // The table holds the daemon's scene as of frame seq(): it has had a COMPLETE frame and
    // every CHANGED frame since applied.
    bool current() const { return current_; }
    // The seq of the last frame applied (0 before the first).
    std::uint64_t seq() const { return seq_; }
    // Every object, in the scene's order (the COMPLETE frame's), each as of the frame that
    // last changed it. When not current(), the last poses known.
    const google::protobuf::RepeatedPtrField<v1::ObjectFrame>& objects() const { return objects_; }
    // The object of that id, or null.
    const v1::ObjectFrame* find(std::int32_t id) const;
    // Its position in objects(), or -1.
    int indexOf(std::int32_t id) const;

    // `frame.objects` replaced by the table's objects, every one, in scene order; the scope
    // COMPLETE when the table is current (objects_base_seq 0), else left as the frame had it.
    // Reuses the frame's own ObjectFrames, so a frame handed back every time allocates nothing
    // once it has held a whole scene.
    void fill(v1::Frame& frame) const;
    // apply(), then fill() a CHANGED frame once the table has had a COMPLETE one: a reader
    // of a recording hands each frame through this to see every object in it.
    Update applyAndFill(v1::Frame& frame);

private:
    google::protobuf::RepeatedPtrField<v1::ObjectFrame> objects_;
    std::unordered_map<std::int32_t, int> index_; // id -> position in objects_
    std::uint64_t seq_ = 0;
    bool current_ = false;
    // No object given to apply() since clear() had fields unknown to this build (a newer
    // daemon's): the copies of the table's objects then need not look for any in them.
    bool plain_ = true;
};

} // namespace handd::client
