// An ObjectFrame copied into another in place, field by field: no allocation once it has its
// sub-messages.
#pragma once

#include "handd/v1/handd.pb.h"

namespace handd::client {

// `to` becomes `from`, the same bytes as `to.CopyFrom(from)` gives. CopyFrom clears `to`
// first, and protobuf's Clear deletes a message's sub-messages, so every copy of a pose
// allocated its Pose, Vec3s and Quat again: a whole 16,384-object scene filled into a frame
// was some 80,000 allocations and as many frees. Here the sub-messages stay, their fields set.
// Unknown fields (a newer daemon's) on either side, or a .proto whose ObjectFrame, Pose, Vec3
// or Quat differ from the fields this copies, take CopyFrom.
void copyObject(const v1::ObjectFrame& from, v1::ObjectFrame& to);
// The same without looking for unknown fields in `from` (a reflection call for each of its
// messages, as dear as the copy): for a caller that knows it has none (KeptScene, which looks
// at every object it is given).
void copyKnownObject(const v1::ObjectFrame& from, v1::ObjectFrame& to);
// Whether `o` or one of its messages has fields unknown to this build.
bool hasUnknownFields(const v1::ObjectFrame& o);

// Whether copyObject() copies field by field: the four messages' fields are the ones it knows.
bool objectCopyKnowsTheSchema();

} // namespace handd::client
