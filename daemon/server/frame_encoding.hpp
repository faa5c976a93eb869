// Frames as the bytes sessions write: one encoding per contents subset, shared by every shard.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

#include "daemon/server/subscription.hpp"
#include "handd/v1/handd.pb.h"
#include "wire/framing.hpp"
#include "wire/object_mirror.hpp"

namespace handd::server {

// ServerMessage{frame}, delimited: the varint length, the envelope's tag and length, then
// the Frame serialised straight into the same buffer (no ServerMessage, no second copy).
wire::SharedBytes encodeFrameMessage(const v1::Frame& frame);
// The message of encodeFrameMessage() with only `contents` (seq, times and sample ages are
// always kept), cut from `whole`, that message for the same frame: its fields are copied
// as they are, no Frame is copied or serialised again. `whole` itself for kAllContents.
wire::SharedBytes frameSubsetMessage(const wire::SharedBytes& whole, ContentMask contents);
// The message of `whole` (a message of encodeFrameMessage()) with `contents` only and its
// objects those of `mirror` (at the same frame) changed after frame `base`, every object for
// base 0: OBJECTS_SCOPE_COMPLETE when that is every object, else OBJECTS_SCOPE_CHANGED with
// objects_base_seq `base` (docs/protocol.md, Object deltas). Without CONTENT_OBJECTS in
// `contents` it is frameSubsetMessage's. `complete`: set to whether it lists every object.
wire::SharedBytes objectsFrameMessage(const wire::SharedBytes& whole, ContentMask contents,
                                      const wire::ObjectMirror& mirror, std::uint64_t base,
                                      bool* complete = nullptr);

// Each published frame's encodings by contents mask, made once for all io threads: the
// first shard that needs a mask encodes it (the whole frame first, the source of every
// subset), the others take the same bytes. A slot per publication, kDepth of them: a
// shard more than kDepth frames behind the newest one encoded encodes for itself.
class FrameEncodings {
public:
    static constexpr std::size_t kDepth = 32; // 32 ms at 1 kHz

    // `publication`: the number the server gave the frame when it was published (from 1,
    // rising), so that a frame object reused for a later tick is never mistaken for the
    // earlier one. Any io thread.
    wire::SharedBytes get(std::uint64_t publication, const v1::Frame& frame, ContentMask contents);
    // The frame with its objects from `mirror`, changed after `base` (objectsFrameMessage),
    // for the sessions that did not get the frame before it: every shard's mirror is the same
    // at a publication, so the first that needs (base, contents) encodes it for all, up to
    // kObjectEncodings of them a publication. Publication 0: made, not kept.
    wire::SharedBytes getObjects(std::uint64_t publication, const v1::Frame& frame,
                                 ContentMask contents, const wire::ObjectMirror& mirror,
                                 std::uint64_t base);
    static constexpr std::size_t kObjectEncodings = 16;
    // Encodings made (whole frames and subsets), for tests: each once per publication.
    std::uint64_t made() const { return made_.load(std::memory_order_relaxed); }
    // Of them, frames with every object made from a mirror (a session's first, after a scene
    // change or a SceneRequest, every frame of a session before minor 8).
    std::uint64_t completeMade() const { return complete_.load(std::memory_order_relaxed); }

private:
    struct Slot {
        std::mutex mutex;
        std::uint64_t publication = 0; // 0: never used
        std::array<wire::SharedBytes, 64> by_mask;
        struct Objects {
            std::uint64_t base = 0;
            ContentMask mask = 0;
            wire::SharedBytes bytes;
        };
        std::vector<Objects> objects; // getObjects'
    };
    wire::SharedBytes make(Slot* slot, const v1::Frame& frame, ContentMask contents);

    std::array<Slot, kDepth> slots_;
    std::atomic<std::uint64_t> made_{0};
    std::atomic<std::uint64_t> complete_{0};
};

} // namespace handd::server
