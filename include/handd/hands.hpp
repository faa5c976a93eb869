// Every hand of a frame and of a Welcome, whichever daemon sent them (protocol minor 9).
#pragma once

#include "handd/v1/handd.pb.h"

namespace handd::client {

// The most hands a daemon drives. A frame or Welcome listing more is read up to this many
// (the rest is ignored), so no count from the wire sizes anything.
inline constexpr int kMaxHands = 2;

// One hand of a frame, pointing into it (keep the frame while it is used): a minor-9 frame's
// `hands[i]`, or, from a daemon that drives one hand (or is older than minor 9), the frame's
// top-level fields with the side the Welcome gives.
class FrameHand {
public:
    int index() const { return index_; }
    v1::HandSide side() const { return side_; }
    const v1::SampleTiming& glove() const { return *glove_; }
    const v1::SampleTiming& tracker() const { return *tracker_; }
    bool hasMeasured() const { return has_measured_; }
    const v1::HandState& measured() const { return *measured_; }
    bool hasCorrected() const { return has_corrected_; }
    const v1::HandState& corrected() const { return *corrected_; }
    const google::protobuf::RepeatedPtrField<v1::SensorFrame>& sensors() const { return *sensors_; }
    const google::protobuf::RepeatedPtrField<v1::JointPose>& openxrJoints() const {
        return *openxr_joints_;
    }
    const v1::WristPoses& wrist() const { return *wrist_; }

    // Hand `index` of the frame's `hands`.
    FrameHand(const v1::HandFrame& hand, int index);
    // The frame's top-level hand (hand 0), whose side the Welcome's `hand` says.
    FrameHand(const v1::Frame& frame, v1::HandSide side);

private:
    int index_ = 0;
    v1::HandSide side_ = v1::HAND_SIDE_UNSPECIFIED;
    const v1::SampleTiming* glove_;
    const v1::SampleTiming* tracker_;
    bool has_measured_ = false;
    const v1::HandState* measured_;
    bool has_corrected_ = false;
    const v1::HandState* corrected_;
    const google::protobuf::RepeatedPtrField<v1::SensorFrame>* sensors_;
    const google::protobuf::RepeatedPtrField<v1::JointPose>* openxr_joints_;
    const v1::WristPoses* wrist_;
};

// How many hands the frame carries: its `hands` (at most kMaxHands), else 1.
int handCount(const v1::Frame& frame);
// Hand h (0 <= h < handCount(frame)) of the frame: from `hands` when the frame has them, else
// (h 0) its top-level fields, the side `welcome`'s hand. Throws std::out_of_range beyond.
FrameHand frameHand(const v1::Frame& frame, int h, const v1::Welcome& welcome);

// How many hands the daemon drives, from its Welcome: its `hands` (at most kMaxHands), else 1.
int handCount(const v1::Welcome& welcome);
// Hand h's model (geometry, sensors, side): `hands[h]` when listed, else (h 0) `hand`.
const v1::HandModel& handModel(const v1::Welcome& welcome, int h);

} // namespace handd::client
