// The events the loop publishes: an object's grasp state changed, a device was lost or found,
// the scene was replaced.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "daemon/runtime/tick_source.hpp"
#include "handd/v1/handd.pb.h"
#include "model/model.hpp"
#include "wire/framing.hpp"

namespace handd::runtime {

// A device without a link of its own (simulated, replayed) is reported lost when its newest
// sample is older than this; a driver with a link reports its own state instead.
inline constexpr std::int64_t kDeviceLostNs = 500'000'000;

v1::DeviceState toProto(drivers::DeviceState state);
v1::HandSide toProto(drivers::Handedness side);

// Loop thread only. Events are sent on changes, so they are rare: building an Event may
// allocate, unlike the rest of a tick.
class TickEvents {
public:
    using Publish = std::function<void(const v1::Event&)>;
    // An event already encoded: a delimited ServerMessage.
    using PublishEncoded = std::function<void(wire::SharedBytes)>;

    void setPublisher(Publish publish) { publish_ = std::move(publish); }
    void setEncodedPublisher(PublishEncoded publish) { publish_encoded_ = std::move(publish); }
    // With more than one hand, logs name the hand a device belongs to ("hand 1 glove ...").
    void setHandCount(int hands) { hand_count_ = hands; }
    // A new scene: every object starts FREE_HAND.
    void resetObjects(std::size_t count);
    // A new scene replaced the old one: its SceneChanged event, before the frame `first_seq`
    // that is the first to carry it, published encoded. `scene`: the new objects as a
    // serialised v1::Scene (PreparedScene::scene_bytes, made off the loop), copied once.
    void sceneChanged(const std::string& scene, std::uint64_t first_seq, std::int64_t now_ns);
    // Grasp state changes of this tick's result (frame `seq`), each naming its hand: a secure
    // grasp passing from one hand to the other is a change too.
    void grasp(const model::TickResult& result, std::uint64_t seq, std::int64_t now_ns);
    // Devices without a link: lost after kDeviceLostNs without a new sample, found again with
    // the next one. `seq` 0: no sample yet.
    void presence(int hand, v1::DeviceRole role, const std::string& spec, std::uint64_t seq,
                  std::int64_t sample_ns, std::int64_t now_ns);
    // A driver's notice: a state change is logged and published as a DeviceEvent at once;
    // an error (only the first of its kind is queued) is logged, once.
    void device(const DeviceNotice& notice, const std::string& spec, drivers::Handedness side);

private:
    Publish publish_;
    PublishEncoded publish_encoded_;
    std::vector<model::GraspState> grasp_;
    std::string handLabel(int hand) const; // "" with one hand, else "hand H "
    std::vector<int> grasp_hand_;          // the hand whose state grasp_ is: 0 for FREE_HAND
    int hand_count_ = 1;
    std::array<bool, model::kMaxHands> glove_present_{};
    std::array<bool, model::kMaxHands> tracker_present_{};
};

} // namespace handd::runtime
