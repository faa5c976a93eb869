// Every hand of a frame and of a Welcome: `hands` when a frame has them, else its top level.
#include "handd/hands.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace handd::client {

FrameHand::FrameHand(const v1::HandFrame& hand, int index)
    : index_(index)
    , side_(hand.side())
    , glove_(&hand.glove())
    , tracker_(&hand.tracker())
    , has_measured_(hand.has_measured())
    , measured_(&hand.measured())
    , has_corrected_(hand.has_corrected())
    , corrected_(&hand.corrected())
    , sensors_(&hand.sensors())
    , openxr_joints_(&hand.openxr_joints())
    , wrist_(&hand.wrist()) {}

FrameHand::FrameHand(const v1::Frame& frame, v1::HandSide side)
    : side_(side)
    , glove_(&frame.glove())
    , tracker_(&frame.tracker())
    , has_measured_(frame.has_measured())
    , measured_(&frame.measured())
    , has_corrected_(frame.has_corrected())
    , corrected_(&frame.corrected())
    , sensors_(&frame.sensors())
    , openxr_joints_(&frame.openxr_joints())
    , wrist_(&frame.wrist()) {}

int handCount(const v1::Frame& frame) {
    return frame.hands_size() > 0 ? std::min(frame.hands_size(), kMaxHands) : 1;
}

FrameHand frameHand(const v1::Frame& frame, int h, const v1::Welcome& welcome) {
    if (h < 0 || h >= handCount(frame))
        throw std::out_of_range("frameHand: the frame has no hand " + std::to_string(h));
    if (frame.hands_size() > 0)
        return FrameHand(frame.hands(h), h);
    return FrameHand(frame, welcome.hand().side());
}

int handCount(const v1::Welcome& welcome) {
    return welcome.hands_size() > 0 ? std::min(welcome.hands_size(), kMaxHands) : 1;
}

const v1::HandModel& handModel(const v1::Welcome& welcome, int h) {
    if (h < 0 || h >= handCount(welcome))
        throw std::out_of_range("handModel: the Welcome has no hand " + std::to_string(h));
    return welcome.hands_size() > 0 ? welcome.hands(h) : welcome.hand();
}

} // namespace handd::client
