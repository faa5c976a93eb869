// The reader thread: handd's newest frames, each hand into its ring, reconnecting when handd goes.
#include "clients/openxr/frame_reader.hpp"

#include <chrono>
#include <cstdio>
#include <exception>

#include "handd/client.hpp"
#include "handd/endpoint.hpp"
#include "handd/hands.hpp"

namespace handd::openxr {

bool HandStore::drives(Side side) const {
    std::lock_guard lock(mutex_);
    return rings_[static_cast<int>(side)]->size() > 0;
}

Pick HandStore::sampleAt(Side side, std::int64_t t_ns, HandSample& out) const {
    // The copies under the lock, the extrapolation (26 slerps) after it: the reader waits
    // only for the copies.
    thread_local HandSample newest, before;
    double s = 0.0;
    Pick pick;
    {
        std::lock_guard lock(mutex_);
        pick = rings_[static_cast<int>(side)]->copyFor(t_ns, newest, before, s);
    }
    if (pick == Pick::Extrapolated && s > 0.0)
        extrapolate(before, newest, s, out);
    else if (pick != Pick::None)
        out = newest;
    return pick;
}

void HandStore::push(Side side, const HandSample& sample) {
    std::lock_guard lock(mutex_);
    rings_[static_cast<int>(side)]->push(sample);
}

void HandStore::clear() {
    std::lock_guard lock(mutex_);
    rings_[0]->clear();
    rings_[1]->clear();
}

bool toSample(const google::protobuf::RepeatedPtrField<v1::JointPose>& joints,
              const v1::SampleTiming& glove, const v1::SampleTiming& tracker, std::int64_t tick_ns,
              HandSample& out) {
    if (joints.size() != kJoints)
        return false;
    out.tick_ns = tick_ns;
    out.glove_valid = glove.valid();
    out.glove_stale = glove.stale();
    out.tracker_valid = tracker.valid();
    out.tracker_stale = tracker.stale();
    out.tracker_age_ns = tracker.age_ns();
    for (int j = 0; j < kJoints; ++j) {
        const v1::Pose& pose = joints[j].pose();
        JointPose& o = out.joints[static_cast<std::size_t>(j)];
        o.position = {pose.position().x(), pose.position().y(), pose.position().z()};
        o.orientation = glm::dquat(pose.orientation().w(), pose.orientation().x(),
                                   pose.orientation().y(), pose.orientation().z());
        o.radius = joints[j].radius();
    }
    return true;
}

FrameReader::FrameReader(std::string endpoint, HandStore& store)
    : endpoint_(std::move(endpoint))
    , store_(store)
    , thread_([this] { run(); }) {}

FrameReader::~FrameReader() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
}

bool FrameReader::pause(int ms) {
    std::unique_lock lock(mutex_);
    wake_.wait_for(lock, std::chrono::milliseconds(ms), [this] { return stop_.load(); });
    return !stop_;
}

void FrameReader::run() {
    const std::string endpoint = endpoint_.empty() ? client::defaultUnixEndpoint() : endpoint_;
    client::Options options;
    options.client_name = "openxr-layer";
    // The joints only, LATEST at every tick: each tick's frame while the reader keeps up (the
    // ring finds the one nearest a time among them), and after a stall the newest, never a
    // backlog of old ones (the client drops the frames behind the newest it has read).
    options.subscription.add_contents(v1::CONTENT_OPENXR_JOINTS);
    options.subscription.set_delivery(v1::DELIVERY_LATEST);
    options.max_rate_hz = 0.0;
    options.complete_objects = false;
    options.timeout = std::chrono::milliseconds(1000);
    bool said_unreachable = false;
    v1::ServerMessage message;
    while (!stop_) {
        client::Client client;
        try {
            client.connect(endpoint, options);
        } catch (const std::exception& e) {
            if (!said_unreachable)
                std::fprintf(stderr,
                             "XR_APILAYER_handd_hand_tracking: handd at %s: %s; "
                             "hands inactive, retrying\n",
                             endpoint.c_str(), e.what());
            said_unreachable = true;
            if (!pause(500))
                return;
            continue;
        }
        said_unreachable = false;
        connections_.fetch_add(1, std::memory_order_relaxed);
        store_.clear();
        const v1::Welcome welcome = client.welcome();
        while (!stop_ && client.connected()) {
            try {
                if (!client.next(message, std::chrono::milliseconds(100)) || !message.has_frame())
                    continue;
            } catch (const std::exception& e) {
                std::fprintf(stderr, "XR_APILAYER_handd_hand_tracking: %s\n", e.what());
                break;
            }
            const v1::Frame& frame = message.frame();
            for (int h = 0; h < client::handCount(frame); ++h) {
                const client::FrameHand hand = client::frameHand(frame, h, welcome);
                if (hand.side() != v1::HAND_SIDE_LEFT && hand.side() != v1::HAND_SIDE_RIGHT)
                    continue;
                HandSample sample;
                if (toSample(hand.openxrJoints(), hand.glove(), hand.tracker(),
                             frame.tick_monotonic_ns(), sample))
                    store_.push(hand.side() == v1::HAND_SIDE_LEFT ? Side::Left : Side::Right,
                                sample);
            }
            frames_.fetch_add(1, std::memory_order_relaxed);
        }
        store_.clear();
        if (!stop_)
            std::fprintf(stderr,
                         "XR_APILAYER_handd_hand_tracking: lost handd at %s, "
                         "reconnecting\n",
                         endpoint.c_str());
        if (!pause(200))
            return;
    }
}

} // namespace handd::openxr
