// Which of the kept scene's objects each object topic's next sample carries: what changed since
// its last sample, and a slice of the rest, so the scene's size costs what moves (docs/dds.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include <handd_msgs/msg/ObjectGrasp.h>

#include "handd/v1/handd.pb.h"

namespace handd::dds {

// One topic's schedule over the positions of the client library's kept scene (KeptScene).
// A sample carries every object changed since the topic's last sample, then the next objects
// of a round robin over the whole scene, as many as keep every object re-sent at least
// `refresh_hz` times a second: a late subscriber, a lost best-effort sample and tf2's buffer
// (whose time-specific lookups need a frame's transforms around the time asked) see every
// object within a period, while a static 16,384-object scene costs 16,384 transforms a second
// instead of 16,384 a sample.
class ObjectSchedule {
public:
    // 0: every object in every sample (what the topic did before object deltas).
    void configure(double refresh_hz);
    // The kept scene holds `count` objects anew (a COMPLETE frame: a new session, a scene
    // change, a step that changed them all): the next sample carries every one.
    void replaced(std::size_t count);
    // The object at position `index` of the kept scene changed.
    void changed(int index);
    // The positions the sample of the tick at `tick_ns` (CLOCK_MONOTONIC) carries, each once,
    // the changed ones first; the changes are then taken.
    const std::vector<int>& take(std::int64_t tick_ns);
    std::size_t count() const { return count_; }

private:
    double refresh_hz_ = 1.0;
    std::size_t count_ = 0;
    bool all_ = true;
    std::vector<int> changed_, picked_;
    std::vector<std::uint8_t> marked_; // per position: in changed_ or picked_ already
    std::size_t cursor_ = 0;           // the round robin's next position
    double credit_ = 0.0;              // objects of the round robin owed, fractions kept
    std::int64_t last_ns_ = 0;
};

// The objects a ContactStates carries: every object a hand is grasping or holding (the few the
// hands touch), and once more as FREE each one released since the sample before; an object
// absent is free. Kept from the frames' object deltas, so a sample costs the grasped objects,
// not the scene.
class GraspSet {
public:
    // A COMPLETE frame: `objects` is the whole scene.
    void replaced(const google::protobuf::RepeatedPtrField<v1::ObjectFrame>& objects);
    // An object of a CHANGED frame.
    void changed(const v1::ObjectFrame& object);
    void clear();
    // Held objects by id, then those released since the last take(); the releases are taken.
    const std::vector<handd_msgs_msg_dds__ObjectGrasp_>& take();

private:
    std::map<std::int32_t, handd_msgs_msg_dds__ObjectGrasp_> held_;
    std::map<std::int32_t, handd_msgs_msg_dds__ObjectGrasp_> released_;
    std::vector<handd_msgs_msg_dds__ObjectGrasp_> out_;
};

} // namespace handd::dds
