// The real handd (sim devices), the real handd-dds and a Cyclone subscriber: what arrives on
// DDS equals the client library's frames of the same ticks, at the rates asked, across a
// restart of handd.
#include <algorithm>
#include <csignal>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "handd/client.hpp"
#include "handd/subscriptions.hpp"
#include "tests/dds/dds_loopback.hpp"
#include "tests/dds/dds_reader.hpp"
#include "tests/integration/daemon_process.hpp"

namespace handd::testing {
namespace {

std::size_t median(std::vector<std::size_t> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

using Clock = std::chrono::steady_clock;

// Every frame of a daemon through the client library, by its tick's wall time (the stamp
// handd-dds gives each sample).
class FrameLog {
public:
    explicit FrameLog(const std::string& endpoint) {
        client::Options options;
        options.client_name = "test-dds";
        options.subscription = client::everyFrameSubscription();
        client_.connect(endpoint, options);
        thread_ = std::thread([this] { run(); });
    }
    ~FrameLog() {
        stop_ = true;
        thread_.join();
    }
    std::optional<v1::Frame> at(std::int64_t stamp_ns) {
        std::lock_guard lock(mutex_);
        const auto it = frames_.find(stamp_ns);
        if (it == frames_.end())
            return std::nullopt;
        return it->second;
    }
    std::int64_t first() {
        std::lock_guard lock(mutex_);
        return frames_.empty() ? 0 : frames_.begin()->first;
    }
    std::int64_t last() {
        std::lock_guard lock(mutex_);
        return frames_.empty() ? 0 : frames_.rbegin()->first;
    }
    const v1::Welcome& welcome() const { return client_.welcome(); }
    // The frame of a sample's stamp. Missing only where the daemon dropped frames for this
    // (slow, under a sanitizer) client, which it says: anything else fails.
    std::optional<v1::Frame> of(std::int64_t stamp_ns) {
        auto frame = at(stamp_ns);
        if (!frame) {
            std::lock_guard lock(mutex_);
            EXPECT_GT(dropped_, 0U) << "no frame of stamp " << stamp_ns << " and none dropped";
        }
        return frame;
    }

private:
    void run() {
        v1::ServerMessage m;
        while (!stop_) {
            if (!client_.next(m, std::chrono::milliseconds(100))) {
                // A client too slow for every frame (a sanitizer on a busy host) is sent away
                // by the daemon: back, the frames missed are counted as dropped.
                if (!client_.connected()) {
                    {
                        std::lock_guard lock(mutex_);
                        ++dropped_;
                    }
                    try {
                        client_.reconnect();
                    } catch (const std::exception&) {
                        std::this_thread::sleep_for(std::chrono::milliseconds(50));
                    }
                }
                continue;
            }
            if (m.has_frame()) {
                std::lock_guard lock(mutex_);
                if (frames_.size() < 30000)
                    frames_[m.frame().tick_wall_ns()] = std::move(*m.mutable_frame());
            } else if (m.has_event() && m.event().has_frames_dropped()) {
                dropped_ += m.event().frames_dropped().count();
            }
        }
    }
    client::Client client_;
    std::thread thread_;
    std::atomic<bool> stop_{false};
    std::mutex mutex_;
    std::map<std::int64_t, v1::Frame> frames_;
    std::uint64_t dropped_ = 0;
};

const char* kFingers[] = {"thumb", "index", "middle", "ring", "little"};
const char* kJoints[] = {"abduction", "flex0", "flex1", "flex2"};

void expectPose(const PoseCopy& got, const v1::Pose& want) {
    EXPECT_EQ(got.px, want.position().x());
    EXPECT_EQ(got.py, want.position().y());
    EXPECT_EQ(got.pz, want.position().z());
    EXPECT_EQ(got.qw, want.orientation().w());
    EXPECT_EQ(got.qx, want.orientation().x());
    EXPECT_EQ(got.qy, want.orientation().y());
    EXPECT_EQ(got.qz, want.orientation().z());
}

void expectJoints(const JointStateCopy& got, const v1::HandState& want) {
    EXPECT_EQ(got.frame_id, "lab");
    ASSERT_EQ(got.names.size(), 20U);
    ASSERT_EQ(got.position.size(), 20U);
    for (int j = 0; j < 20; ++j) {
        EXPECT_EQ(got.names[j], std::string("it_right_") + kFingers[j / 4] + "_" + kJoints[j % 4]);
        EXPECT_EQ(got.position[j], want.joint_angles(j)) << got.names[j];
    }
}

// The frame's object a frame id or name "<prefix><id>" names, or null.
const v1::ObjectFrame* objectOf(const v1::Frame& frame, const std::string& name,
                                const std::string& prefix) {
    if (!name.starts_with(prefix))
        return nullptr;
    const int id = std::stoi(name.substr(prefix.size()));
    for (const v1::ObjectFrame& o : frame.objects())
        if (o.id() == id)
            return &o;
    return nullptr;
}

// The median of the intervals between the samples' stamps, in ms.
template <typename T, typename F> double medianIntervalMs(const std::vector<T>& items, F stamp) {
    std::vector<double> gaps;
    for (std::size_t i = 1; i < items.size(); ++i)
        gaps.push_back((stamp(items[i]) - stamp(items[i - 1])) / 1e6);
    if (gaps.empty())
        return 0;
    std::sort(gaps.begin(), gaps.end());
    return gaps[gaps.size() / 2];
}

// The rate asked, by the ticks' own stamps: never faster over the whole span, and in a plain
// build the median interval is the period (the median ignores a best-effort loss). Under a
// sanitizer on a busy host handd-dds may read too few of its LATEST frames to keep a fast
// rate, and how few depends on the host: there only never faster.
template <typename T, typename F>
void expectRate(const std::vector<T>& items, F stamp, double period_ms) {
    ASSERT_GE(items.size(), 3U);
    const double span_ms = static_cast<double>(stamp(items.back()) - stamp(items.front())) / 1e6;
    EXPECT_LE(static_cast<double>(items.size() - 1), span_ms / period_ms * 1.05 + 1.0)
        << "faster than every " << period_ms << " ms";
    const double median = medianIntervalMs(items, stamp);
#ifdef HANDD_SANITIZER_SLOWDOWN
    EXPECT_GE(median, 0.85 * period_ms - 0.5);
#else
    EXPECT_NEAR(median, period_ms, 0.15 * period_ms + 0.5);
#endif
}

// Waits (generously) until `enough` says the subscriber has enough.
template <typename F> bool waitFor(Subscriber& sub, BridgeProcess& bridge, F enough) {
    const auto deadline = Clock::now() + std::chrono::seconds(40);
    while (Clock::now() < deadline && bridge.running()) {
        sub.take();
        if (enough())
            return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
}

constexpr const char* kConfig = R"(
namespace = "it"
world_frame = "lab"
frame_prefix = "it_"
reconnect_max_ms = 200
[topics.joint_states]
rate_hz = 100
[topics.joint_states_measured]
rate_hz = 100
[topics.tf]
rate_hz = 50
[topics.markers]
rate_hz = 20
)";

TEST(DdsStream, SamplesEqualTheClientsFramesAtTheRatesAskedAcrossARestart) {
    LoopbackDds dds;
    const std::string socket = dds.dir() + "/handd.sock";
    auto daemon =
        std::make_unique<DaemonProcess>(std::vector<std::string>{"--listen", "unix:" + socket});
    Subscriber sub(dds.domain(), "it");
    BridgeProcess bridge(dds.dir(), "domain_id = " + std::to_string(dds.domain()) +
                                        "\nconnect = \"unix:" + socket + "\"\n" + kConfig +
                                        "[topics.contacts]\nrate_hz = 250\n");
    FrameLog frames(daemon->unix());
    ASSERT_TRUE(waitFor(sub, bridge, [&] {
        const std::int64_t from = frames.first();
        const auto after = [from](const auto& v, auto stamp) {
            return std::count_if(v.begin(), v.end(),
                                 [&](const auto& x) { return from != 0 && stamp(x) > from; });
        };
        return after(sub.joint_states, [](const auto& j) { return j.stamp_ns; }) >= 30 &&
               after(sub.joint_states_measured, [](const auto& j) { return j.stamp_ns; }) >= 30 &&
               after(sub.tf, [](const auto& t) { return t.empty() ? 0 : t[0].stamp_ns; }) >= 15 &&
               after(sub.markers,
                     [](const auto& m) { return m.empty() ? 0 : m.back().stamp_ns; }) >= 6 &&
               after(sub.contacts, [](const auto& c) { return c.stamp_ns; }) >= 300 &&
               !sub.scenes.empty();
    })) << bridge.log();
    // The frames of the last samples taken have reached the test's own client too.
    const std::int64_t newest = sub.contacts.back().stamp_ns;
    ASSERT_TRUE(waitFor(sub, bridge, [&] { return frames.last() >= newest; }));
    const std::int64_t from = frames.first();

    std::size_t compared = 0;
    for (const JointStateCopy& j : sub.joint_states) {
        if (j.stamp_ns <= from || j.stamp_ns > newest)
            continue;
        const auto frame = frames.of(j.stamp_ns);
        if (!frame)
            continue;
        expectJoints(j, frame->corrected());
        ++compared;
    }
    for (const JointStateCopy& j : sub.joint_states_measured) {
        if (j.stamp_ns <= from || j.stamp_ns > newest)
            continue;
        const auto frame = frames.of(j.stamp_ns);
        if (!frame)
            continue;
        expectJoints(j, frame->measured());
        ++compared;
    }
    std::map<std::int32_t, int> tf_objects; // samples that carried each object
    for (const TfCopy& tf : sub.tf) {
        if (tf.empty() || tf[0].stamp_ns <= from || tf[0].stamp_ns > newest)
            continue;
        const auto frame = frames.of(tf[0].stamp_ns);
        if (!frame)
            continue;
        // The hand's frames, then the objects this sample carries (those that changed since
        // the last, and the refresh's slice): at most every object, each at its frame's pose.
        ASSERT_GE(tf.size(), 1U + 26U);
        ASSERT_LE(tf.size(), 1U + 26U + static_cast<std::size_t>(frame->objects_size()));
        for (const TransformCopy& t : tf) {
            EXPECT_EQ(t.parent, "lab");
            EXPECT_EQ(t.stamp_ns, tf[0].stamp_ns);
        }
        EXPECT_EQ(tf[0].child, "it_right_wrist");
        expectPose(tf[0].pose, frame->corrected().world_from_wrist());
        for (int k = 0; k < 26; ++k)
            expectPose(tf[1 + k].pose, frame->openxr_joints(k).pose());
        // HAND_JOINT_INDEX_TIP is 11, openxr_joints is indexed by value - 1.
        EXPECT_EQ(tf[1 + 10].child, "it_right_xr_index_tip");
        for (std::size_t k = 27; k < tf.size(); ++k) {
            const v1::ObjectFrame* o = objectOf(*frame, tf[k].child, "it_object_");
            ASSERT_NE(o, nullptr) << tf[k].child;
            expectPose(tf[k].pose, o->world_from_object());
            ++tf_objects[o->id()];
        }
        ++compared;
    }
    // Both objects, the rolled sphere and the still box, within the samples compared.
    EXPECT_GT(tf_objects[1], 0);
    EXPECT_GT(tf_objects[2], 0);
    const v1::Welcome& welcome = frames.welcome();
    for (const MarkerArrayCopy& markers : sub.markers) {
        if (markers.empty() || markers.back().stamp_ns <= from || markers.back().stamp_ns > newest)
            continue;
        const auto frame = frames.of(markers.back().stamp_ns);
        if (!frame)
            continue;
        std::size_t sensors = 0, objects = 0, bones = 0;
        for (const MarkerCopy& m : markers) {
            EXPECT_EQ(m.frame_id, "lab");
            if (m.ns == "it_right_sensors") {
                const v1::SensorFrame& s = frame->sensors(static_cast<int>(sensors++));
                EXPECT_EQ(m.id, s.index());
                EXPECT_EQ(m.type, 2); // SPHERE
                EXPECT_EQ(m.pose.px, s.displayed_centre().x());
                EXPECT_EQ(m.pose.py, s.displayed_centre().y());
                EXPECT_EQ(m.pose.pz, s.displayed_centre().z());
                EXPECT_EQ(m.sx, 2 * welcome.hand().sensors(s.index()).radius());
                // docs/dds.md: red in contact, yellow correcting, green free.
                const bool contact = s.state() == v1::SENSOR_STATE_CONTACT;
                const bool correcting = s.state() == v1::SENSOR_STATE_CORRECTION;
                EXPECT_EQ(m.r, contact ? 0.9F : correcting ? 1.0F : 0.2F);
                EXPECT_EQ(m.g, contact ? 0.1F : correcting ? 0.8F : 0.7F);
            } else if (m.ns == "it_objects" && m.action == 0) {
                const v1::ObjectFrame* found = objectOf(*frame, "o_" + std::to_string(m.id), "o_");
                ASSERT_NE(found, nullptr) << m.id;
                const v1::ObjectFrame& o = *found;
                ++objects;
                expectPose(m.pose, o.world_from_object());
                // The test daemon's scene: sphere 1 of radius 0.04, box 2 of 0.02 x 0.03 x 0.04.
                if (o.id() == 1) {
                    EXPECT_EQ(m.type, 2);
                    EXPECT_DOUBLE_EQ(m.sx, 0.08);
                } else {
                    EXPECT_EQ(m.type, 1); // CUBE
                    EXPECT_DOUBLE_EQ(m.sy, 0.06);
                    EXPECT_DOUBLE_EQ(m.sz, 0.08);
                }
            } else if (m.ns == "it_right_bones") {
                EXPECT_EQ(m.type, 5); // LINE_LIST: wrist to base and three bones per finger
                EXPECT_EQ(m.points, 5U * 4U * 2U);
                ++bones;
            }
        }
        EXPECT_EQ(sensors, static_cast<std::size_t>(frame->sensors_size()));
        EXPECT_LE(objects, static_cast<std::size_t>(frame->objects_size()));
        EXPECT_EQ(bones, 1U);
        ++compared;
    }
    std::uint64_t previous_tick = 0;
    for (const ContactCopy& c : sub.contacts) {
        if (c.stamp_ns <= from || c.stamp_ns > newest)
            continue;
        EXPECT_GT(c.tick, previous_tick);
        previous_tick = c.tick;
        const auto frame = frames.of(c.stamp_ns);
        if (!frame)
            continue;
        EXPECT_EQ(c.tick, frame->tick());
        EXPECT_EQ(c.seq, frame->seq());
        ASSERT_EQ(c.hands.size(), 1U);
        EXPECT_EQ(c.sides[0], "right");
        ASSERT_EQ(c.hands[0].size(), static_cast<std::size_t>(frame->sensors_size()));
        for (std::size_t i = 0; i < c.hands[0].size(); ++i) {
            const SensorCopy& s = c.hands[0][i];
            const v1::SensorFrame& want = frame->sensors(static_cast<int>(i));
            EXPECT_EQ(s.index, want.index());
            EXPECT_EQ(s.state, want.state());
            EXPECT_EQ(s.transition, want.transition());
            EXPECT_EQ(s.object_id, want.object_id());
            EXPECT_EQ(s.fc, want.fc());
            if (!std::isnan(want.mu())) {
                EXPECT_EQ(s.mu, want.mu());
            }
            // Object 2 has its own µmax (0.8), the others the daemon's default.
            const double mu_max = want.object_id() < 0    ? 0.0
                                  : want.object_id() == 2 ? 0.8
                                                          : welcome.params().mu_max();
            EXPECT_EQ(s.mu_max, mu_max);
        }
        // Every object a hand holds, each at its grasp state; the others are free (one just
        // released is listed once as free).
        for (const v1::ObjectFrame& o : frame->objects()) {
            const auto listed = std::find_if(c.objects.begin(), c.objects.end(),
                                             [&](const auto& x) { return x[0] == o.id(); });
            if (o.grasp() == v1::GRASP_STATE_GRASPING ||
                o.grasp() == v1::GRASP_STATE_SECURE_GRASP) {
                ASSERT_NE(listed, c.objects.end()) << "held object " << o.id() << " not listed";
                EXPECT_EQ((*listed)[1], o.grasp());
            } else if (listed != c.objects.end()) {
                EXPECT_EQ((*listed)[1], v1::GRASP_STATE_FREE_HAND);
            }
        }
        ++compared;
    }
    // Most samples met their frame (all of them unless the test's client lost some, which a
    // sanitizer's client on a busy host does by the hundred).
#ifdef HANDD_SANITIZER_SLOWDOWN
    EXPECT_GE(compared, 10U);
#else
    EXPECT_GE(compared, (30U + 30U + 15U + 6U + 300U) / 2);
#endif
    sub.take();
    ASSERT_FALSE(sub.status.empty());
    EXPECT_EQ(sub.scenes.back(), 2U);
    EXPECT_TRUE(sub.status.back().daemon_connected);
    EXPECT_EQ(sub.status.back().devices, 2U);

    expectRate(
        sub.joint_states, [](const JointStateCopy& x) { return x.stamp_ns; }, 10.0);
    expectRate(
        sub.tf, [](const TfCopy& t) { return t[0].stamp_ns; }, 20.0);
    expectRate(
        sub.markers, [](const MarkerArrayCopy& m) { return m.back().stamp_ns; }, 50.0);
    expectRate(
        sub.contacts, [](const ContactCopy& c) { return c.stamp_ns; }, 4.0);

    // handd restarts (its unit's Restart=on-failure): handd-dds reconnects by itself.
    daemon.reset();
    const std::size_t before = sub.joint_states.size();
    daemon =
        std::make_unique<DaemonProcess>(std::vector<std::string>{"--listen", "unix:" + socket});
    ASSERT_TRUE(waitFor(sub, bridge, [&] {
        return sub.joint_states.size() >= before + 10 && !sub.status.empty() &&
               sub.status.back().daemon_connected && sub.status.back().reconnects >= 1;
    })) << bridge.log();
    EXPECT_TRUE(bridge.running());
}

// A daemon of two hands: one JointState and one TFMessage carry both, each named by its side.
TEST(DdsStream, TwoHandsInOneMessageNamedBySide) {
    LoopbackDds dds;
    const std::string socket = dds.dir() + "/handd.sock";
    DaemonProcess daemon(
        {"--glove", "sim:hand-over", "--tracker", "sim:hand-over", "--listen", "unix:" + socket});
    Subscriber sub(dds.domain(), "it");
    BridgeProcess bridge(dds.dir(), "domain_id = " + std::to_string(dds.domain()) +
                                        "\nconnect = \"unix:" + socket + "\"\n" + kConfig +
                                        "[topics.contacts]\nrate_hz = 0\n");
    FrameLog frames(daemon.unix());
    // A joint state, a TF message and a contact state whose ticks the test's client has too
    // (it may lose some under a sanitizer: the daemon drops frames for a slow client).
    std::optional<JointStateCopy> j;
    std::optional<TfCopy> tf;
    std::optional<v1::Frame> frame, tf_frame;
    std::vector<std::string> sides;
    ASSERT_TRUE(waitFor(sub, bridge, [&] {
        for (std::size_t i = 0; !frame && i < sub.joint_states.size(); ++i) {
            if ((frame = frames.at(sub.joint_states[i].stamp_ns)))
                j = sub.joint_states[i];
        }
        for (std::size_t i = 0; !tf_frame && i < sub.tf.size(); ++i) {
            if ((tf_frame = frames.at(sub.tf[i][0].stamp_ns)))
                tf = sub.tf[i];
        }
        if (!sub.contacts.empty())
            sides = sub.contacts.back().sides;
        return frame && tf_frame && !sides.empty();
    })) << bridge.log();
    ASSERT_EQ(frame->hands_size(), 2);
    ASSERT_EQ(j->names.size(), 40U);
    for (int h = 0; h < 2; ++h) {
        const std::string side = h == 0 ? "it_right_" : "it_left_";
        for (int k = 0; k < 20; ++k) {
            EXPECT_EQ(j->names[h * 20 + k], side + kFingers[k / 4] + "_" + kJoints[k % 4]);
            EXPECT_EQ(j->position[h * 20 + k], frame->hands(h).corrected().joint_angles(k));
        }
    }
    ASSERT_GE(tf->size(), 2U * 27U);
    ASSERT_LE(tf->size(), 2U * 27U + static_cast<std::size_t>(tf_frame->objects_size()));
    EXPECT_EQ((*tf)[0].child, "it_right_wrist");
    expectPose((*tf)[0].pose, tf_frame->hands(0).corrected().world_from_wrist());
    EXPECT_EQ((*tf)[27].child, "it_left_wrist");
    expectPose((*tf)[27].pose, tf_frame->hands(1).corrected().world_from_wrist());
    EXPECT_EQ((*tf)[27 + 26].child, "it_left_xr_little_tip");
    expectPose((*tf)[27 + 26].pose, tf_frame->hands(1).openxr_joints(25).pose());
    EXPECT_EQ(sides, (std::vector<std::string>{"right", "left"}));

    // Rate 0 is every tick, reliably: the ticks follow each other, but where the daemon
    // dropped frames for a handd-dds that fell behind, which its status says.
    ASSERT_TRUE(waitFor(sub, bridge, [&] { return sub.contacts.size() >= 200; }));
    std::size_t gaps = 0;
    for (std::size_t i = 1; i < sub.contacts.size(); ++i) {
        EXPECT_GT(sub.contacts[i].tick, sub.contacts[i - 1].tick);
        gaps += sub.contacts[i].tick != sub.contacts[i - 1].tick + 1 ? 1 : 0;
    }
    sub.take();
    ASSERT_FALSE(sub.status.empty());
    if (sub.status.back().frames_dropped == 0 && sub.status.back().reconnects == 0) {
        EXPECT_EQ(gaps, 0U);
    }
}

// A scene of many still objects: a sample carries what changed and a slice of the rest, not
// the whole scene each time, and every object is re-sent within its refresh period (tf2's
// buffer, a late RViz). Contacts list only the objects held: none here.
TEST(DdsObjects, StillObjectsAreRefreshedNotSentInEverySample) {
    LoopbackDds dds;
    const std::string socket = dds.dir() + "/handd.sock";
    constexpr int kObjects = 2000;
    const std::string scene = dds.dir() + "/still.toml";
    {
        std::ofstream out(scene);
        for (int id = 1; id <= kObjects; ++id)
            out << "[[object]]\nid = " << id << "\nshape = \"sphere\"\nradius = 0.01\n"
                << "position = [" << 10.0 + 0.03 * (id % 100) << ", " << 10.0 + 0.03 * (id / 100)
                << ", 1.0]\n\n";
    }
    DaemonProcess daemon({"--scene", scene, "--listen", "unix:" + socket});
    Subscriber sub(dds.domain(), "it");
    BridgeProcess bridge(dds.dir(), "domain_id = " + std::to_string(dds.domain()) +
                                        "\nconnect = \"unix:" + socket + "\"\n" + R"(
namespace = "it"
frame_prefix = "it_"
[topics.tf]
rate_hz = 50
[topics.markers]
rate_hz = 20
[topics.contacts]
rate_hz = 50
)");
    // 50 Hz TF refreshing 2,000 objects once a second (the default): 40 a sample; 3 s of
    // samples.
    ASSERT_TRUE(waitFor(sub, bridge, [&] {
        return sub.tf.size() >= 150 && sub.contacts.size() >= 20;
    })) << bridge.log();
    std::size_t full = 0;
    std::vector<std::size_t> slices; // the objects of each sample that is not the whole scene
    std::map<std::string, int> seen;
    for (std::size_t i = 0; i < sub.tf.size(); ++i) {
        const std::size_t objects = sub.tf[i].size() - 27U;
        if (objects == kObjects) {
            ++full;
            continue;
        }
        slices.push_back(objects);
        if (i + 50 >= sub.tf.size())
            continue; // a second before the end: all of the refresh's round
        for (std::size_t k = 27; k < sub.tf[i].size(); ++k) {
            const TransformCopy& t = sub.tf[i][k];
            ++seen[t.child];
            const int id = std::stoi(t.child.substr(std::string("it_object_").size()));
            EXPECT_NEAR(t.pose.px, 10.0 + 0.03 * (id % 100), 1e-9) << t.child;
            EXPECT_NEAR(t.pose.py, 10.0 + 0.03 * (id / 100), 1e-9) << t.child;
        }
    }
    // The session's first sample has the whole scene (a COMPLETE frame; volatile, it may
    // have gone before the reader matched), the others a slice.
    EXPECT_LE(full, 2U);
    // The slice grows with the time since the last sample (a stalled bridge catches up), so a
    // loaded host makes a few large ones: the typical sample is what must stay small.
    ASSERT_FALSE(slices.empty());
    EXPECT_LT(median(slices), static_cast<std::size_t>(kObjects) / 20)
        << "samples carry the whole scene";
    EXPECT_EQ(seen.size(), static_cast<std::size_t>(kObjects)) << "objects never refreshed";
    for (const ContactCopy& c : sub.contacts)
        EXPECT_TRUE(c.objects.empty()) << c.objects.size() << " objects, none held";
    std::vector<std::size_t> marker_slices;
    for (std::size_t i = 0; i < sub.markers.size(); ++i) {
        std::size_t n = 0;
        for (const MarkerCopy& m : sub.markers[i])
            n += m.ns == "it_objects" && m.action == 0 ? 1 : 0;
        if (n != static_cast<std::size_t>(kObjects))
            marker_slices.push_back(n);
    }
    ASSERT_FALSE(marker_slices.empty());
    EXPECT_LT(median(marker_slices), static_cast<std::size_t>(kObjects) / 8); // 100 at 20 Hz
}

// The devices' counters and rates move during a session: the daemon's status replies, not the
// Welcome's figures of its first tenth of a second.
TEST(DdsStatus, DeviceCountersFollowTheDaemon) {
    LoopbackDds dds;
    const std::string socket = dds.dir() + "/handd.sock";
    DaemonProcess daemon({"--listen", "unix:" + socket});
    Subscriber sub(dds.domain(), "it");
    BridgeProcess bridge(dds.dir(), "domain_id = " + std::to_string(dds.domain()) +
                                        "\nconnect = \"unix:" + socket + "\"\n" + kConfig +
                                        "[topics.status]\nrate_hz = 4\n");
    std::optional<StatusCopy> first;
    ASSERT_TRUE(waitFor(sub, bridge, [&] {
        for (const StatusCopy& st : sub.status) {
            if (!st.daemon_connected || st.device.empty())
                continue;
            if (!first)
                first = st;
            else if (st.received_ns - first->received_ns > 3'000'000'000LL)
                return true;
        }
        return false;
    })) << bridge.log();
    const StatusCopy& last = sub.status.back();
    ASSERT_EQ(last.device.size(), first->device.size());
    for (std::size_t d = 0; d < last.device.size(); ++d) {
        // 3 s of a 100 or 120 Hz sim device: hundreds of samples more (wide: a loaded host).
        EXPECT_GT(last.device[d].samples, first->device[d].samples + 100) << "device " << d;
        EXPECT_GT(last.device[d].sample_rate_hz, 50.0);
        EXPECT_LT(last.device[d].sample_rate_hz, 200.0);
    }
}

// The heartbeat goes on while the daemon is stopped (SIGSTOP: connected, silent) and while it
// is away, saying daemon_connected false in both.
TEST(DdsStatus, HeartbeatGoesOnWhileTheDaemonIsHungOrAway) {
    LoopbackDds dds;
    const std::string socket = dds.dir() + "/handd.sock";
    auto daemon =
        std::make_unique<DaemonProcess>(std::vector<std::string>{"--listen", "unix:" + socket});
    Subscriber sub(dds.domain(), "it");
    BridgeProcess bridge(dds.dir(), "domain_id = " + std::to_string(dds.domain()) +
                                        "\nconnect = \"unix:" + socket + "\"\n" + kConfig +
                                        "[topics.status]\nrate_hz = 5\n");
    ASSERT_TRUE(waitFor(sub, bridge, [&] {
        return !sub.status.empty() && sub.status.back().daemon_connected;
    })) << bridge.log();
    // Hung: within the 2 s bound and a heartbeat, daemon_connected false; samples go on.
    ASSERT_EQ(::kill(daemon->pid(), SIGSTOP), 0);
    const std::size_t at_stop = sub.status.size();
    const bool said_silent = waitFor(sub, bridge, [&] {
        return sub.status.size() > at_stop && !sub.status.back().daemon_connected;
    });
    std::this_thread::sleep_for(std::chrono::seconds(2));
    sub.take();
    const std::size_t while_stopped = sub.status.size() - at_stop;
    const bool still_silent = !sub.status.back().daemon_connected;
    ::kill(daemon->pid(), SIGCONT);
    ASSERT_TRUE(said_silent) << bridge.log();
    EXPECT_TRUE(still_silent);
    // 5 Hz for over 2 s (wide: a loaded host).
    EXPECT_GE(while_stopped, 5U);
    ASSERT_TRUE(waitFor(sub, bridge, [&] { return sub.status.back().daemon_connected; }));

    // Away: the heartbeat goes on, not connected.
    daemon.reset();
    ASSERT_TRUE(waitFor(sub, bridge, [&] { return !sub.status.back().daemon_connected; }));
    const std::size_t at_loss = sub.status.size();
    std::this_thread::sleep_for(std::chrono::seconds(2));
    sub.take();
    EXPECT_GE(sub.status.size() - at_loss, 5U);
    for (std::size_t i = at_loss; i < sub.status.size(); ++i)
        EXPECT_FALSE(sub.status[i].daemon_connected);
    EXPECT_TRUE(bridge.running());
}

// Over TCP without the control token the daemon refuses the status request: handd-dds says so
// once, does not ask again that session (each refusal costs the peer's back-off), and streams
// on with the counters as of the connection.
TEST(DdsStatus, ARefusedStatusRequestIsNotRepeated) {
    LoopbackDds dds;
    DaemonProcess daemon;
    Subscriber sub(dds.domain(), "it");
    BridgeProcess bridge(dds.dir(), "domain_id = " + std::to_string(dds.domain()) +
                                        "\nconnect = \"" + daemon.tcp() + "\"\n" + kConfig +
                                        "[topics.status]\nrate_hz = 4\n");
    ASSERT_TRUE(waitFor(sub, bridge, [&] {
        return bridge.log().find("status refused") != std::string::npos &&
               sub.joint_states.size() >= 100;
    })) << bridge.log();
    std::this_thread::sleep_for(std::chrono::seconds(3));
    sub.take();
    const std::string log = bridge.log();
    EXPECT_EQ(log.find("status refused"), log.rfind("status refused")) << log;
    EXPECT_NE(log.find("not authorised"), std::string::npos) << log;
    ASSERT_FALSE(sub.status.empty());
    EXPECT_TRUE(sub.status.back().daemon_connected);
    EXPECT_EQ(sub.status.back().devices, 2U);
}

} // namespace
} // namespace handd::testing
