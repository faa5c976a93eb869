// Where the loop's ticks come from: the live devices on the wall clock, or a recording.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "daemon/runtime/tracker_placement.hpp"
#include "drivers/api/glove_driver.hpp"
#include "drivers/api/tracker_driver.hpp"
#include "handd/v1/handd.pb.h"
#include "model/calibration.hpp"
#include "model/model.hpp"

namespace handd::runtime {

// One hand's device samples of a tick.
struct HandInputs {
    drivers::GloveSample glove;
    drivers::TrackerSample tracker;
};

// The inputs of one tick: hands[0, hand_count), each from its own glove and tracker.
struct TickInputs {
    std::int64_t tick_ns = 0; // CLOCK_MONOTONIC of the tick (a recording's: its own)
    double time_s = 0.0;      // model time
    std::array<HandInputs, model::kMaxHands> hands{};
    int hand_count = 1;
};

// What a recording applies between its ticks, as the run it was made from did. `hand`: the
// hand a record is of (0 for a one-hand recording's).
class RecordedSteps {
public:
    virtual ~RecordedSteps() = default;
    virtual void recordedScene(std::vector<model::Object> objects) = 0;
    virtual void recordedParams(const model::Params& params) = 0;
    virtual void recordedHand(int hand, const model::HandGeometry& geometry) = 0;
    virtual void recordedCalibration(int hand, const model::Calibration& calibration) = 0;
    virtual void recordedPlacement(int hand, const TrackerPlacement& placement) = 0;
    virtual void recordedControl(const v1::Control& control) = 0;
};

// A device as the status shows it.
struct DeviceFigures {
    std::string spec;
    std::uint64_t samples = 0;
};

// A state change or the first error of a kind, heard by a driver's listener on the device's
// thread and queued for the loop (which logs it and publishes it as an Event).
struct DeviceNotice {
    v1::DeviceRole role = v1::DEVICE_ROLE_UNSPECIFIED;
    int hand = 0; // whose device it is
    drivers::DeviceEvent event;
    std::int64_t monotonic_ns = 0; // when the listener heard it
};

// The loop paces itself on absolute deadlines; a source says what each deadline's tick sees.
class TickSource {
public:
    virtual ~TickSource() = default;
    // Before the loop starts: a recording applies what it holds before its first tick, so
    // that the first Welcome already shows the recorded scene.
    virtual void prepare(RecordedSteps& steps) { (void)steps; }
    virtual void start() = 0; // devices start delivering samples
    virtual void stop() = 0;  // and stop; idempotent
    // The tick due at `deadline_ns` (model time `time_s`). A recording applies its steps up
    // to its next tick through `steps` first. false: no more ticks (the recording ended).
    virtual bool next(std::int64_t deadline_ns, double time_s, TickInputs& out,
                      RecordedSteps& steps) = 0;
    // Live sources skip deadlines that passed while the loop was late (the model time jumps
    // with them); a recording runs every tick it holds, late or not.
    virtual bool live() const = 0;
    // Per hand, h in [0, handCount()).
    virtual int handCount() const { return 1; }
    virtual std::string gloveLayout(int hand = 0) const = 0; // a model::layoutName
    virtual int gloveChannels(int hand = 0) const = 0;
    virtual DeviceFigures glove(int hand = 0) const = 0; // any thread
    virtual DeviceFigures tracker(int hand = 0) const = 0;

    // The devices' links (drivers::linklessHealth() for devices without one: simulated,
    // replayed) and the glove's side as it reports it; any thread.
    virtual const drivers::DeviceHealth& gloveHealth(int hand = 0) const {
        (void)hand;
        return drivers::linklessHealth();
    }
    virtual const drivers::DeviceHealth& trackerHealth(int hand = 0) const {
        (void)hand;
        return drivers::linklessHealth();
    }
    virtual drivers::Handedness gloveHandedness(int hand = 0) const {
        (void)hand;
        return drivers::Handedness::Unknown;
    }
    // Loop thread: the next queued notice into `out`; false when there is none (then
    // nothing is allocated). noticeDrops(): notices the bounded queue had no room for.
    virtual bool nextNotice(DeviceNotice& out) {
        (void)out;
        return false;
    }
    virtual std::uint64_t noticeDrops() const { return 0; }
};

} // namespace handd::runtime
