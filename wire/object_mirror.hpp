// The scene's objects as a stream of frames with object deltas left them, each kept encoded.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "handd/v1/handd.pb.h"

namespace handd::wire {

// Follows a stream of frames (docs/protocol.md, "Object deltas"), frame after frame: each
// object's ObjectFrame as the last frame that listed it had it, and the seq of that frame.
// From it the frame listing every object, or those changed since an earlier frame, is written
// without any Frame being built: the server's sessions that skipped frames, the frame
// recorder. Kept encoded, so that writing them out is a copy.
class ObjectMirror {
public:
    // Frame.objects is field 11, length-delimited: tag byte (11 << 3) | 2.
    static constexpr char kObjectsTag = 0x5a;

    // The frame's objects. COMPLETE (or UNSPECIFIED: a frame that lists every object, as a
    // daemon before minor 8 sent them): the scene is replaced by them, in their order;
    // CHANGED: each one listed replaces the one of its id (an id not in the scene is counted
    // and ignored). Allocates only when the scene grows.
    void apply(const v1::Frame& frame);
    // As apply(), but the objects of a frame that replaces the scene are not encoded: the
    // mirror holds the frame, and an object of it is encoded where it is read (most often
    // by catchUp() into another mirror, on that one's thread). For the server's mirror of the
    // newest frame, which is only caught up from: encoding a scene of 16,384 objects there
    // cost the loop some 2 ms a scene load. Every reader gives what apply() would.
    void applyHeld(const std::shared_ptr<const v1::Frame>& frame);
    // Takes from `newer` (the same stream, further on) what changed after this one's seq:
    // the whole scene when it was replaced since, else the objects changed since. The objects
    // `newer` holds unencoded are held here too (sharing its frame) until encodeHeld(), so
    // that a catch-up under a lock copies no more than pointers.
    void catchUp(const ObjectMirror& newer);
    // Every held object encoded, the held frame let go: what apply() would have left.
    void encodeHeld();

    std::uint64_t seq() const { return seq_; }            // of the last frame applied (0: none)
    std::uint64_t sceneSeq() const { return scene_seq_; } // of the last COMPLETE applied
    std::size_t size() const { return entries_.size(); }
    std::uint64_t unknownIds() const { return unknown_ids_; }
    // The objects changed after frame `base` (every object when base is 0 or before the scene
    // was replaced), in scene order, appended to `out` as Frame.objects fields (tag, length,
    // ObjectFrame). Returns how many.
    std::size_t appendObjects(std::uint64_t base, std::string& out) const;
    // The bytes appendObjects would append.
    std::size_t objectsBytes(std::uint64_t base) const;
    // Object i's ObjectFrame, parsed (tests, the recorder's checks).
    bool object(std::size_t i, v1::ObjectFrame& out) const;
    std::uint64_t changedSeq(std::size_t i) const { return entries_[i].changed_seq; }

private:
    struct Entry {
        int id = 0;
        std::uint64_t changed_seq = 0;
        std::string body; // the ObjectFrame, serialised, unless `held` stands for it
        const v1::ObjectFrame* held = nullptr; // in held_, not yet encoded (applyHeld())
    };
    void set(std::size_t index, const v1::ObjectFrame& object, std::uint64_t seq);
    // apply() (no `hold`) or applyHeld() (`hold` is the frame).
    void update(const v1::Frame& frame, const std::shared_ptr<const v1::Frame>& hold);
    void replaceScene(const v1::Frame& frame, bool hold);
    void applyChanges(const v1::Frame& frame);
    // Entry `e` of another mirror as this one's entry `i` (a held one points into the same
    // frame, which the caller makes this one's held_ too).
    void take(std::size_t i, const Entry& e);
    static std::size_t bodySize(const Entry& e);

    std::vector<Entry> entries_;
    std::shared_ptr<const v1::Frame> held_; // the frame that replaced the scene (applyHeld())
    std::vector<std::pair<int, std::size_t>> by_id_; // (id, index), sorted by id
    std::uint64_t seq_ = 0;
    std::uint64_t scene_seq_ = 0;
    std::uint64_t unknown_ids_ = 0;
};

} // namespace handd::wire
