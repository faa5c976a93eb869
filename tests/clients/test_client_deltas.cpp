// The clients' kept scene against the real daemon's object deltas (issue 23): after a run in
// which boxes are pushed and the scenario starts over (a scene change), clients that skipped
// frames hold the daemon's scene bit for bit, compared with a reference client of minor 7
// (every object in every frame) at the same seq: a LATEST client at 20 Hz, a slow LATEST reader
// whose frames are deltas folded by the library, handview's live source, and a `handlog
// --record` recording read back by the library and by `handlog play --all-objects`.
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "clients/handlog/json/frame_json.hpp"
#include "clients/handview/stream/live_stream.hpp"
#include "handd/client.hpp"
#include "handd/scene.hpp"
#include "recording/session/session_recording.hpp"
#include "tests/client_seam/client_seam.hpp"
#include "tests/clients/scenario_daemon.hpp"
#include "tests/unit/client/scene_frames.hpp"

using namespace handd;
using namespace std::chrono_literals;
namespace {

using handd::testing::bytesOf;

std::string runCommand(const std::string& command, int& status) {
    std::string out;
    FILE* p = popen(command.c_str(), "r");
    char buf[65536];
    for (std::size_t n = 0; p && (n = std::fread(buf, 1, sizeof(buf), p)) > 0;)
        out.append(buf, n);
    const int s = p ? pclose(p) : -1;
    status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
    return out;
}

// press-two-boxes: the index pushes two boxes from about 1 s to 2 s, and the scenario starts
// over every 4 s with its scene loaded again: 6 s hold both, and a scene change.
constexpr auto kRun = 6000ms;

// Every frame of the reference session (minor 7, EVERY_FRAME): complete, by seq.
class Reference {
public:
    explicit Reference(const std::string& endpoint) {
        client::Options o;
        o.client_name = "deltas-reference";
        o.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME);
        o.subscription.add_contents(v1::CONTENT_OBJECTS); // what handlog records below
        handd::testing::connectAsMinor(client_, endpoint, 7, o);
        thread_ = std::thread([this] { run(); });
    }
    ~Reference() { stop(); }
    void stop() {
        stop_ = true;
        if (thread_.joinable())
            thread_.join();
    }
    // Waits until frame `seq` is in (at most 5 s); null when it never came.
    const v1::Frame* frame(std::uint64_t seq) {
        const auto deadline = std::chrono::steady_clock::now() + 5s;
        for (;;) {
            {
                std::lock_guard lock(mutex_);
                if (const auto it = frames_.find(seq); it != frames_.end())
                    return &it->second;
                if (newest_ > seq || std::chrono::steady_clock::now() > deadline)
                    return nullptr;
            }
            std::this_thread::sleep_for(5ms);
        }
    }
    std::uint64_t dropped() const { return dropped_; }

private:
    void run() {
        v1::ServerMessage m;
        while (!stop_) {
            if (!client_.next(m, 100ms))
                continue;
            if (m.has_event() && m.event().has_frames_dropped())
                dropped_ += m.event().frames_dropped().count();
            if (!m.has_frame())
                continue;
            std::lock_guard lock(mutex_);
            newest_ = m.frame().seq();
            frames_[newest_] = m.frame();
        }
    }
    client::Client client_;
    std::thread thread_;
    std::atomic<bool> stop_{false};
    std::atomic<std::uint64_t> dropped_{0};
    std::mutex mutex_;
    std::map<std::uint64_t, v1::Frame> frames_;
    std::uint64_t newest_ = 0;
};

// A frame's objects, each as its bytes.
std::vector<std::string>
objectBytes(const google::protobuf::RepeatedPtrField<v1::ObjectFrame>& objects) {
    std::vector<std::string> out;
    for (const auto& o : objects)
        out.push_back(bytesOf(o));
    return out;
}

// A frame with every object, whatever its scope says (COMPLETE, or UNSPECIFIED: the
// reference's, of minor 7), as a client of minor 8 sees it made whole.
v1::Frame completeAs8(v1::Frame f) {
    f.set_objects_scope(v1::OBJECTS_SCOPE_COMPLETE);
    f.clear_objects_base_seq();
    return f;
}

struct Seen {
    std::uint64_t seq = 0;
    std::vector<std::string> objects;
};

} // namespace

TEST(ClientDeltas, EveryClientEndsWithTheDaemonsScene) {
    handd::testing::ScenarioDaemon daemon("press-two-boxes");
    const std::string rec = ::testing::TempDir() + "deltas-" + std::to_string(getpid()) + ".hdr";
    Reference reference(daemon.tcp());

    // handlog records what a logger of minor 8 receives: deltas, bytes as received.
    FILE* handlog = popen((std::string(HANDLOG_BIN) + " --connect " + daemon.tcp() +
                           " --duration 6 --contents objects --record " + rec + " 2>&1")
                              .c_str(),
                          "r");
    ASSERT_NE(handlog, nullptr);

    // handview's live source: every object drawn.
    view::LiveOptions view_options;
    view_options.endpoint = daemon.tcp();
    view_options.wants.display_hz = 30.0;
    auto view = std::make_unique<view::LiveStream>(view_options);

    // A LATEST client at 20 Hz, every object in each frame (the default).
    std::vector<Seen> slow_rate;
    client::Client at20;
    client::Options o20;
    o20.client_name = "deltas-20hz";
    o20.max_rate_hz = 20.0;
    at20.connect(daemon.tcp(), o20);

    // A LATEST reader of every tick that reads slowly and pings now and then (frames read while
    // it waits for a Pong are dropped): its frames are deltas on the one it read before.
    client::Client slow;
    client::Options oslow;
    oslow.client_name = "deltas-slow";
    oslow.max_rate_hz = 0.0;
    oslow.complete_objects = false;
    slow.connect(daemon.tcp(), oslow);
    client::KeptScene slow_folded; // from what next() returned alone
    std::vector<Seen> slow_seen;
    int slow_changed = 0, slow_folded_changes = 0;

    const auto end = std::chrono::steady_clock::now() + kRun;
    v1::ServerMessage m;
    int reads = 0;
    while (std::chrono::steady_clock::now() < end) {
        while (at20.next(m, 0ms))
            if (m.has_frame()) {
                EXPECT_NE(m.frame().objects_scope(), v1::OBJECTS_SCOPE_CHANGED)
                    << "complete_objects: every frame handed out is whole";
                slow_rate.push_back({m.frame().seq(), objectBytes(m.frame().objects())});
            }
        if (slow.next(m, 0ms) && m.has_frame()) {
            const auto& f = m.frame();
            if (f.objects_scope() == v1::OBJECTS_SCOPE_CHANGED) {
                ++slow_changed;
                slow_folded_changes += f.objects_base_seq() + 1 < f.seq() ? 1 : 0;
            }
            const auto update = slow_folded.apply(f);
            EXPECT_NE(update, client::KeptScene::Update::Lost) << "seq " << f.seq();
            slow_seen.push_back({f.seq(), objectBytes(slow_folded.objects())});
            if (++reads % 10 == 0)
                slow.ping();
        }
        std::this_thread::sleep_for(25ms);
    }
    const client::KeptScene at20_scene = at20.scene();
    const client::KeptScene slow_scene = slow.scene();
    const auto view_snapshot = view->latest();
    view.reset();
    at20.close();
    slow.close();

    std::string handlog_out;
    char buf[4096];
    for (std::size_t n = 0; (n = std::fread(buf, 1, sizeof(buf), handlog)) > 0;)
        handlog_out.append(buf, n);
    ASSERT_EQ(pclose(handlog), 0) << handlog_out;

    // On a busy host the reference (EVERY_FRAME) may lose a few frames: those seqs are not
    // compared, and they must stay few.
    int compared = 0, missing = 0;
    auto expectScene = [&](const std::string& who, std::uint64_t seq,
                           const std::vector<std::string>& objects) {
        const v1::Frame* ref = reference.frame(seq);
        if (ref == nullptr) {
            ++missing;
            return;
        }
        ++compared;
        EXPECT_EQ(objects, objectBytes(ref->objects())) << who << " at seq " << seq;
    };

    ASSERT_GT(slow_rate.size(), 50u);
    for (const auto& s : slow_rate)
        expectScene("20 Hz client", s.seq, s.objects);
    ASSERT_TRUE(at20_scene.current());
    expectScene("20 Hz client's scene()", at20_scene.seq(), objectBytes(at20_scene.objects()));

    ASSERT_GT(slow_seen.size(), 50u);
    for (const auto& s : slow_seen)
        expectScene("slow reader", s.seq, s.objects);
    ASSERT_TRUE(slow_scene.current());
    expectScene("slow reader's scene()", slow_scene.seq(), objectBytes(slow_scene.objects()));
    EXPECT_GT(slow_changed, 0) << "the daemon sent no deltas";
    EXPECT_GT(slow_folded_changes, 0) << "no frame folded in changes it was not the first with";

    ASSERT_NE(view_snapshot, nullptr);
    expectScene("handview", view_snapshot->frame.seq(),
                objectBytes(view_snapshot->frame.objects()));
    EXPECT_LE(missing * 10, compared)
        << missing << " seqs the reference lost (it counted " << reference.dropped() << " dropped)";

    // The recording: deltas, each on the frame before, that the library makes whole again,
    // every one equal to the reference's frame; and handlog play prints the same.
    recording::SessionRecordingReader reader(rec);
    client::KeptScene recorded;
    std::vector<v1::Frame> recorded_complete;
    int changed = 0, smaller = 0;
    std::uint64_t previous = 0;
    while (reader.next(m)) {
        if (!m.has_frame())
            continue;
        auto& f = *m.mutable_frame();
        ASSERT_GT(f.seq(), previous); // losses on a busy host: the next delta is on the last
        previous = f.seq();
        if (f.objects_scope() == v1::OBJECTS_SCOPE_CHANGED) {
            ++changed;
            smaller += f.objects_size() < recorded.objects().size() ? 1 : 0;
        }
        const auto update = recorded.applyAndFill(f);
        ASSERT_TRUE(update == client::KeptScene::Update::Replaced ||
                    update == client::KeptScene::Update::Applied)
            << "seq " << f.seq();
        ASSERT_NE(f.objects_scope(), v1::OBJECTS_SCOPE_CHANGED) << "made whole: " << f.seq();
        if (const v1::Frame* ref = reference.frame(f.seq()); ref != nullptr) {
            ++compared;
            ASSERT_EQ(bytesOf(completeAs8(f)), bytesOf(completeAs8(*ref)))
                << "recorded frame " << f.seq();
        } else {
            ++missing;
        }
        recorded_complete.push_back(f);
    }
    ASSERT_GT(recorded_complete.size(), 4000u);
    EXPECT_LE(missing * 10, compared) << missing << " seqs the reference lost";
    EXPECT_GT(changed, 4000) << "the recording holds no deltas";
    EXPECT_GT(smaller, 1000) << "no delta left out an object at rest";

    int status = 0;
    const auto played = runCommand(
        std::string(HANDLOG_BIN) + " play --all-objects " + rec + " 2>/dev/null", status);
    ASSERT_EQ(status, 0);
    std::istringstream lines(played);
    std::size_t i = 0;
    for (std::string line; std::getline(lines, line); ++i) {
        ASSERT_LT(i, recorded_complete.size());
        ASSERT_EQ(line, handlog::reflectionJson(recorded_complete[i])) << "line " << i;
    }
    EXPECT_EQ(i, recorded_complete.size());
    reference.stop();
    std::filesystem::remove(rec);
}

// Asked for the scene, the daemon's next frame is whole.
TEST(ClientDeltas, ASceneRequestBringsACompleteFrame) {
    handd::testing::ScenarioDaemon daemon("press-two-boxes");
    client::Client c;
    client::Options o;
    o.subscription.set_delivery(v1::DELIVERY_EVERY_FRAME);
    o.complete_objects = false;
    c.connect(daemon.tcp(), o);
    v1::ServerMessage m;
    int changed = 0;
    while (changed < 50 && c.next(m, 2s))
        changed += m.has_frame() && m.frame().objects_scope() == v1::OBJECTS_SCOPE_CHANGED;
    ASSERT_EQ(changed, 50) << "the daemon sent no deltas";
    v1::ClientMessage request;
    request.mutable_scene_request();
    c.send(request);
    bool complete = false;
    for (int frames = 0; frames < 500 && !complete && c.next(m, 2s);)
        if (m.has_frame()) {
            ++frames;
            complete = m.frame().objects_scope() == v1::OBJECTS_SCOPE_COMPLETE;
        }
    EXPECT_TRUE(complete) << "no COMPLETE frame after a SceneRequest";
    EXPECT_EQ(m.frame().objects_size(), 2);
}
