// The reader thread: handd's newest frames, each hand into its ring, reconnecting when handd goes.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "clients/openxr/hand_ring.hpp"
#include "handd/v1/handd.pb.h"

namespace handd::openxr {

enum class Side { Left = 0, Right = 1 };

// Both hands' rings, shared by the reader (writes) and xrLocateHandJointsEXT (copies one
// sample under the lock, a few microseconds: it never waits for the network).
class HandStore {
public:
    // A side handd drives: its newest frame listed it, since the last (re)connection.
    bool drives(Side side) const;
    Pick sampleAt(Side side, std::int64_t t_ns, HandSample& out) const;

    void push(Side side, const HandSample& sample);
    void clear();

private:
    mutable std::mutex mutex_;
    std::unique_ptr<HandRing> rings_[2] = {std::make_unique<HandRing>(),
                                           std::make_unique<HandRing>()};
};

// One hand of a frame as a sample: false when the frame has no OpenXR joints for it.
bool toSample(const google::protobuf::RepeatedPtrField<v1::JointPose>& joints,
              const v1::SampleTiming& glove, const v1::SampleTiming& tracker, std::int64_t tick_ns,
              HandSample& out);

class FrameReader {
public:
    // Starts the thread, which connects to `endpoint` (empty: the default Unix socket).
    FrameReader(std::string endpoint, HandStore& store);
    ~FrameReader(); // stops and joins
    FrameReader(const FrameReader&) = delete;
    FrameReader& operator=(const FrameReader&) = delete;

    std::uint64_t framesRead() const { return frames_.load(std::memory_order_relaxed); }
    std::uint64_t connections() const { return connections_.load(std::memory_order_relaxed); }

private:
    void run();
    // Waits up to `ms` unless stopped; false once stopped.
    bool pause(int ms);

    std::string endpoint_;
    HandStore& store_;
    std::atomic<bool> stop_{false};
    std::atomic<std::uint64_t> frames_{0}, connections_{0};
    std::mutex mutex_;
    std::condition_variable wake_;
    std::thread thread_;
};

} // namespace handd::openxr
