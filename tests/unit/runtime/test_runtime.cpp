// Runtime with simulated devices: consecutive frames; controls applied or refused, early ones too.
// links: handd_runtime handd_sim
#include <algorithm>
#include <atomic>
#include <chrono>
#include <ctime>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include "daemon/runtime/runtime.hpp"
#include "daemon/sim/scenario.hpp"
#include "daemon/sim/sim_devices.hpp"
#include "wire/object_mirror.hpp"

using namespace handd;
using namespace std::chrono_literals;

namespace {

struct Captured {
    std::mutex m;
    std::vector<std::uint64_t> seqs;
    std::size_t objects_in_last = 0; // in the scene as the frames' deltas left it
    wire::ObjectMirror objects;
};

std::unique_ptr<runtime::Runtime> makeRuntime(Captured& captured) {
    runtime::RuntimeConfig config;
    config.rate_hz = 500.0;
    config.model.hands[0] = model::HandGeometry::defaults();
    config.scene = sim::makeScenario("still-hand")->scene();
    auto rt = std::make_unique<runtime::Runtime>(config, sim::makeGlove("still-hand"),
                                                 sim::makeTracker("still-hand"));
    rt->setPublishers({[&captured](std::shared_ptr<const v1::Frame> f) {
                           std::lock_guard lock(captured.m);
                           captured.seqs.push_back(f->seq());
                           captured.objects.apply(*f);
                           captured.objects_in_last = captured.objects.size();
                       },
                       {},
                       {}});
    return rt;
}

v1::Control setNumber(v1::Parameter p, double v) {
    v1::Control c;
    c.set_request_id(7);
    c.mutable_set_parameter()->set_parameter(p);
    c.mutable_set_parameter()->set_number(v);
    return c;
}

} // namespace

TEST(Runtime, PublishesConsecutiveFrames) {
    Captured captured;
    auto rt = makeRuntime(captured);
    rt->start();
    for (int i = 0; i < 300; ++i) {
        std::this_thread::sleep_for(10ms);
        std::lock_guard lock(captured.m);
        if (captured.seqs.size() >= 50)
            break;
    }
    rt->stop();
    std::lock_guard lock(captured.m);
    ASSERT_GE(captured.seqs.size(), 50u);
    for (std::size_t i = 0; i < captured.seqs.size(); ++i)
        EXPECT_EQ(captured.seqs[i], i + 1);
}

TEST(Runtime, ControlsAreAppliedOrRefusedWithReasons) {
    Captured captured;
    auto rt = makeRuntime(captured);

    // Before start (the daemon accepts clients a moment before its loop starts): a request
    // waits for the loop and is applied at its first tick, not refused.
    v1::ControlReply early;
    std::thread before([&] { early = rt->control(setNumber(v1::PARAMETER_KT, 0.25)); });
    std::this_thread::sleep_for(100ms);
    rt->start();
    before.join();
    EXPECT_TRUE(early.ok()) << early.message();
    EXPECT_EQ(rt->welcome().params().kt(), 0.25);

    auto reply = rt->control(setNumber(v1::PARAMETER_KT, 0.5));
    EXPECT_TRUE(reply.ok()) << reply.message();
    EXPECT_EQ(reply.request_id(), 7u);
    EXPECT_EQ(rt->welcome().params().kt(), 0.5);

    reply = rt->control(setNumber(v1::PARAMETER_KR, -1.0));
    EXPECT_FALSE(reply.ok());
    EXPECT_EQ(reply.message(), "kr: expected a number in [0, 100]");

    v1::Control load;
    for (int id : {4, 9}) {
        auto* o = load.mutable_load_scene()->add_objects();
        o->set_id(id);
        o->mutable_shape()->set_kind(v1::SHAPE_KIND_SPHERE);
        o->mutable_shape()->set_radius(0.03);
        o->mutable_world_from_object()->mutable_orientation()->set_w(1.0);
        o->set_mu_max(0.4);
    }
    reply = rt->control(load);
    EXPECT_TRUE(reply.ok()) << reply.message();
    ASSERT_EQ(rt->welcome().scene().objects_size(), 2);
    EXPECT_EQ(rt->welcome().scene().objects(1).id(), 9);
    std::this_thread::sleep_for(50ms);
    {
        std::lock_guard lock(captured.m);
        EXPECT_EQ(captured.objects_in_last, 2u); // frames after the load carry both
    }

    load.mutable_load_scene()->mutable_objects(1)->set_id(4);
    reply = rt->control(load);
    EXPECT_FALSE(reply.ok());
    EXPECT_NE(reply.message().find("used twice"), std::string::npos) << reply.message();

    v1::Control status;
    status.mutable_status();
    reply = rt->control(status);
    EXPECT_TRUE(reply.ok());
    EXPECT_EQ(reply.status().loop().tick_rate_hz(), 500.0);
    EXPECT_EQ(reply.status().devices_size(), 2);
    rt->stop();
    // Stopped: nothing would apply it, so it is refused at once.
    reply = rt->control(setNumber(v1::PARAMETER_KT, 0.75));
    EXPECT_FALSE(reply.ok());
    EXPECT_EQ(reply.message(), "the loop is not running");
}

namespace {

// A glove that sends `count` samples at 100 Hz, then falls silent (a cable pulled).
class FadingGlove final : public drivers::GloveDriver {
public:
    explicit FadingGlove(int count)
        : count_(count) {}
    ~FadingGlove() override { stop(); }
    std::string spec() const override { return "fading"; }
    std::string layout() const override { return "cyberglove22"; }
    int channelCount() const override { return 22; }
    void start(drivers::GloveSink sink) override {
        thread_ = std::thread([this, sink = std::move(sink)] {
            for (int i = 1; i <= count_ && !stop_; ++i) {
                drivers::GloveSample s;
                s.seq = static_cast<std::uint64_t>(i);
                timespec ts{};
                clock_gettime(CLOCK_MONOTONIC, &ts);
                s.device_time_ns = std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
                s.channel_count = 22;
                s.channels.fill(128.0);
                sink(s);
                std::this_thread::sleep_for(10ms);
            }
        });
    }
    void stop() override {
        stop_ = true;
        if (thread_.joinable())
            thread_.join();
    }

private:
    int count_;
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

} // namespace

TEST(Runtime, DevicesAreReportedConnectedThenLost) {
    runtime::RuntimeConfig config;
    config.rate_hz = 500.0;
    config.realtime_priority = 0;
    config.model.hands[0] = model::HandGeometry::defaults();
    auto rt = std::make_unique<runtime::Runtime>(config, std::make_unique<FadingGlove>(20),
                                                 sim::makeTracker("still-hand"));
    std::mutex m;
    std::vector<v1::DeviceEvent> events;
    rt->setPublishers({{},
                       [&](const v1::Event& e) {
                           if (e.has_device()) {
                               std::lock_guard lock(m);
                               events.push_back(e.device());
                           }
                       },
                       {}});
    rt->start();
    // 20 samples take 0.2 s; lost 0.5 s after the last one.
    for (int i = 0; i < 300; ++i) {
        std::this_thread::sleep_for(10ms);
        std::lock_guard lock(m);
        if (events.size() >= 3)
            break;
    }
    std::this_thread::sleep_for(100ms);
    rt->stop();
    std::lock_guard lock(m);
    std::vector<std::pair<v1::DeviceRole, bool>> seen;
    for (const auto& e : events)
        seen.emplace_back(e.role(), e.connected());
    // Glove: connected, then lost; tracker: connected and never lost.
    ASSERT_EQ(std::count(seen.begin(), seen.end(), std::pair{v1::DEVICE_ROLE_GLOVE, true}), 1);
    ASSERT_EQ(std::count(seen.begin(), seen.end(), std::pair{v1::DEVICE_ROLE_GLOVE, false}), 1);
    EXPECT_EQ(std::count(seen.begin(), seen.end(), std::pair{v1::DEVICE_ROLE_TRACKER, true}), 1);
    EXPECT_EQ(std::count(seen.begin(), seen.end(), std::pair{v1::DEVICE_ROLE_TRACKER, false}), 0);
    const auto connected =
        std::find(seen.begin(), seen.end(), std::pair{v1::DEVICE_ROLE_GLOVE, true});
    const auto lost = std::find(seen.begin(), seen.end(), std::pair{v1::DEVICE_ROLE_GLOVE, false});
    EXPECT_LT(connected, lost);
    for (const auto& e : events)
        if (e.role() == v1::DEVICE_ROLE_GLOVE && !e.connected()) {
            EXPECT_EQ(e.spec(), "fading");
            EXPECT_NE(e.message().find("500 ms"), std::string::npos) << e.message();
        }
}

// The watchdog's evidence: the heartbeat moves while the loop ticks, stands still while the
// loop is stuck (here in a publisher), moves again when it is free, and stops with stop().
TEST(Runtime, HeartbeatStandsStillWhileTheLoopIsStuck) {
    std::atomic<bool> stall{false}, stuck{false};
    runtime::RuntimeConfig config;
    config.rate_hz = 500.0;
    config.model.hands[0] = model::HandGeometry::defaults();
    config.scene = sim::makeScenario("still-hand")->scene();
    runtime::Runtime rt(config, sim::makeGlove("still-hand"), sim::makeTracker("still-hand"));
    rt.setPublishers({[&](std::shared_ptr<const v1::Frame>) {
                          while (stall.load()) {
                              stuck.store(true);
                              std::this_thread::sleep_for(1ms);
                          }
                      },
                      {},
                      {}});
    EXPECT_EQ(rt.heartbeat(), 0u);
    rt.start();
    auto waitFor = [](auto condition) {
        for (int i = 0; i < 1000 && !condition(); ++i)
            std::this_thread::sleep_for(5ms);
        return condition();
    };
    ASSERT_TRUE(waitFor([&] { return rt.heartbeat() >= 20; }));
    stall.store(true);
    ASSERT_TRUE(waitFor([&] { return stuck.load(); }));
    const std::uint64_t stuck_at = rt.heartbeat();
    std::this_thread::sleep_for(100ms); // 50 periods
    EXPECT_EQ(rt.heartbeat(), stuck_at);
    stall.store(false);
    EXPECT_TRUE(waitFor([&] { return rt.heartbeat() > stuck_at + 5; }));
    rt.stop();
    const std::uint64_t stopped_at = rt.heartbeat();
    std::this_thread::sleep_for(20ms);
    EXPECT_EQ(rt.heartbeat(), stopped_at);
}
