// The simulated glove and tracker: sample a scenario at the device rate on their own threads.
#include <sstream>
#include <stdexcept>
#include <string>

#include "daemon/sim/periodic_thread.hpp"
#include "daemon/sim/scenario.hpp"
#include "daemon/sim/sim_devices.hpp"

namespace handd::sim {
namespace {

std::unique_ptr<sim::Scenario> needScenario(const SimOptions& o) {
    auto scenario = sim::makeScenario(o.scenario, o.side);
    if (!scenario)
        throw std::invalid_argument("unknown scenario '" + o.scenario + "'");
    if (o.hand < 0 || o.hand >= scenario->handCount())
        throw std::invalid_argument("scenario '" + o.scenario + "' has " +
                                    std::to_string(scenario->handCount()) + " hand(s), no hand " +
                                    std::to_string(o.hand));
    return scenario;
}

// The spec back as text, with what differs from the defaults ("sim:roll-sphere?glove_hz=50").
std::string specText(const SimOptions& o) {
    const SimOptions defaults;
    std::ostringstream out;
    out << "sim:" << o.scenario;
    char sep = '?';
    if (o.glove_hz != defaults.glove_hz) {
        out << sep << "glove_hz=" << o.glove_hz;
        sep = '&';
    }
    if (o.tracker_hz != defaults.tracker_hz) {
        out << sep << "tracker_hz=" << o.tracker_hz;
        sep = '&';
    }
    if (o.side == model::Side::Left)
        out << sep << "side=left";
    return out.str();
}

double scenarioTime(std::int64_t t_ns) {
    return static_cast<double>(t_ns - simOriginNs()) * 1e-9;
}

class SimGlove final : public drivers::GloveDriver {
public:
    SimGlove(const SimOptions& options, model::GloveLayout layout)
        : scenario_(needScenario(options))
        , spec_(specText(options))
        , calibration_(model::Calibration::defaults(layout))
        , rate_hz_(options.glove_hz)
        , hand_(options.hand)
        , side_(scenario_->side(hand_)) {}
    ~SimGlove() override { stop(); }

    drivers::Handedness handedness() const override {
        return side_ == model::Side::Left ? drivers::Handedness::Left : drivers::Handedness::Right;
    }

    std::string spec() const override { return spec_; }
    std::string layout() const override {
        return std::string(model::layoutName(calibration_.layout));
    }
    int channelCount() const override { return model::channelCount(calibration_.layout); }

    void start(drivers::GloveSink sink) override {
        simOriginNs();
        thread_.start(rate_hz_, [this, sink = std::move(sink)](std::int64_t t_ns) {
            drivers::GloveSample sample;
            sample.seq = ++seq_;
            sample.device_time_ns = t_ns;
            sample.channel_count = channelCount();
            const model::JointAngles angles = scenario_->angles(scenarioTime(t_ns), hand_);
            model::rawFromAngles(calibration_, angles,
                                 std::span<double>(sample.channels.data(), sample.channel_count));
            sink(sample);
        });
    }
    void stop() override { thread_.stop(); }

private:
    std::unique_ptr<sim::Scenario> scenario_;
    std::string spec_;
    model::Calibration calibration_;
    double rate_hz_;
    int hand_;
    model::Side side_;
    std::uint64_t seq_ = 0;
    PeriodicThread thread_;
};

class SimTracker final : public drivers::TrackerDriver {
public:
    explicit SimTracker(const SimOptions& options)
        : scenario_(needScenario(options))
        , spec_(specText(options))
        , rate_hz_(options.tracker_hz)
        , hand_(options.hand) {}
    ~SimTracker() override { stop(); }

    std::string spec() const override { return spec_; }

    void start(drivers::TrackerSink sink) override {
        simOriginNs();
        thread_.start(rate_hz_, [this, sink = std::move(sink)](std::int64_t t_ns) {
            drivers::TrackerSample sample;
            sample.seq = ++seq_;
            sample.device_time_ns = t_ns;
            const model::Pose pose = scenario_->worldFromTracker(scenarioTime(t_ns), hand_);
            sample.position = {pose.position.x, pose.position.y, pose.position.z};
            sample.orientation = {pose.orientation.w, pose.orientation.x, pose.orientation.y,
                                  pose.orientation.z};
            sink(sample);
        });
    }
    void stop() override { thread_.stop(); }

private:
    std::unique_ptr<sim::Scenario> scenario_;
    std::string spec_;
    double rate_hz_;
    int hand_;
    std::uint64_t seq_ = 0;
    PeriodicThread thread_;
};

} // namespace

std::unique_ptr<drivers::GloveDriver> makeGlove(const SimOptions& options,
                                                model::GloveLayout layout) {
    return std::make_unique<SimGlove>(options, layout);
}

std::unique_ptr<drivers::TrackerDriver> makeTracker(const SimOptions& options) {
    return std::make_unique<SimTracker>(options);
}

std::unique_ptr<drivers::GloveDriver> makeGlove(std::string_view scenario,
                                                model::GloveLayout layout, double rate_hz) {
    SimOptions options;
    options.scenario = std::string(scenario);
    options.glove_hz = rate_hz;
    return makeGlove(options, layout);
}

std::unique_ptr<drivers::TrackerDriver> makeTracker(std::string_view scenario, double rate_hz) {
    SimOptions options;
    options.scenario = std::string(scenario);
    options.tracker_hz = rate_hz;
    return makeTracker(options);
}

std::int64_t scenarioOriginNs() {
    return simOriginNs();
}

} // namespace handd::sim
