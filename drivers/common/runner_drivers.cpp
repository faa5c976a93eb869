// RunnerGlove / RunnerTracker: the interface methods on top of the runner and an emitter.
#include "drivers/common/runner_drivers.hpp"

namespace handd::drivers {

RunnerGlove::RunnerGlove(GloveInfo info, DeviceRunner::Open open, MakeLink make_link,
                         RunnerOptions options)
    : info_(std::move(info))
    , runner_(
          info_.spec, std::move(open),
          [this, make = std::move(make_link)] { return make(emitter_); }, options) {}

void RunnerGlove::start(GloveSink sink) {
    emitter_.setSink(std::move(sink));
    runner_.start();
}

RunnerTracker::RunnerTracker(std::string spec, DeviceRunner::Open open, MakeLink make_link,
                             RunnerOptions options)
    : spec_(std::move(spec))
    , runner_(
          spec_, std::move(open), [this, make = std::move(make_link)] { return make(emitter_); },
          options) {}

void RunnerTracker::start(TrackerSink sink) {
    emitter_.setSink(std::move(sink));
    runner_.start();
}

} // namespace handd::drivers
