// The SceneChanged event written around a scene encoded beforehand, off the loop.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "model/types.hpp"
#include "wire/framing.hpp"

namespace handd::messages {

// The objects as a serialised v1::Scene (what a Welcome's or a SceneChanged's `scene` holds).
// Some 135 bytes an object: made where a scene is prepared, so that the loop, which installs
// it, only copies it into the event.
wire::SharedBytes encodeScene(std::span<const model::Object> objects);

// The delimited ServerMessage{event{monotonic_ns, scene_changed{scene, first_seq}}} that tells
// clients the scene was replaced (frames from `first_seq` on carry it), byte for byte what
// protobuf writes for that message: `scene` is encodeScene()'s bytes. One copy of them, no
// message built, so that installing a large scene costs the loop a copy.
wire::SharedBytes encodeSceneChanged(const std::string& scene, std::uint64_t first_seq,
                                     std::int64_t monotonic_ns);

} // namespace handd::messages
