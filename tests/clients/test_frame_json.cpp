// The fast Frame and SceneChanged emitters against protobuf's printer: the same bytes, the same
// JSON values, and numbers that read back to the exact doubles, on recorded and on randomised
// edge-value messages.
// links: handd_frame_json handd_client nlohmann_json::nlohmann_json
#include <bit>
#include <cmath>
#include <limits>
#include <random>

#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "clients/handlog/json/frame_json.hpp"
#include "clients/handlog/json/json_number.hpp"
#include "recording/session/session_recording.hpp"

using namespace handd;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

namespace {

std::string fast(const v1::Frame& f) {
    std::string out;
    handlog::appendFrameJson(f, out);
    return out;
}

std::vector<v1::Frame> recordedFrames() {
    recording::SessionRecordingReader reader(HANDD_TEST_DATA "/roll-sphere.hdr");
    std::vector<v1::Frame> frames;
    v1::ServerMessage m;
    while (reader.next(m))
        if (m.has_frame())
            frames.push_back(m.frame());
    return frames;
}

// Random frames whose every field may be absent, empty, extreme or unknown.
class FrameFuzzer {
public:
    explicit FrameFuzzer(std::uint64_t seed)
        : rng_(seed) {}

    v1::Frame frame() {
        v1::Frame f;
        f.set_seq(anyU64());
        f.set_tick(anyU64());
        f.set_time_s(anyDouble());
        f.set_tick_monotonic_ns(anyI64());
        f.set_tick_wall_ns(anyI64());
        if (coin())
            timing(*f.mutable_glove());
        if (coin())
            timing(*f.mutable_tracker());
        if (coin())
            hand(*f.mutable_measured());
        if (coin())
            hand(*f.mutable_corrected());
        for (int i = count(16); i > 0; --i)
            sensor(*f.add_sensors());
        for (int i = count(4); i > 0; --i)
            object(*f.add_objects());
        for (int i = count(27); i > 0; --i) {
            auto& j = *f.add_openxr_joints();
            if (coin())
                pose(*j.mutable_pose());
            j.set_radius(anyDouble());
        }
        if (coin()) {
            auto& w = *f.mutable_wrist();
            if (coin())
                pose(*w.mutable_raw());
            if (coin())
                pose(*w.mutable_filtered());
            w.set_filter_on(coin());
        }
        // Minor 8: the scope, unknown values (a newer minor) included, and the base.
        f.set_objects_scope(static_cast<v1::ObjectsScope>(count(4)));
        if (coin())
            f.set_objects_base_seq(anyU64());
        // Minor 9: hands, each as sparse as the frame's own fields may be.
        for (int i = count(2); i > 0; --i) {
            auto& h = *f.add_hands();
            h.set_side(static_cast<v1::HandSide>(anyEnum(2)));
            if (coin())
                timing(*h.mutable_glove());
            if (coin())
                timing(*h.mutable_tracker());
            if (coin())
                hand(*h.mutable_measured());
            if (coin())
                hand(*h.mutable_corrected());
            for (int k = count(16); k > 0; --k)
                sensor(*h.add_sensors());
            for (int k = count(3); k > 0; --k) {
                auto& j = *h.add_openxr_joints();
                if (coin())
                    pose(*j.mutable_pose());
                j.set_radius(anyDouble());
            }
            if (coin()) {
                pose(*h.mutable_wrist()->mutable_raw());
                h.mutable_wrist()->set_filter_on(coin());
            }
        }
        return f;
    }

    // A SceneChanged event as a ServerMessage, its scene of up to `max_objects` objects.
    v1::ServerMessage sceneChanged(int max_objects) {
        v1::ServerMessage m;
        auto& e = *m.mutable_event();
        e.set_monotonic_ns(anyI64());
        auto& c = *e.mutable_scene_changed();
        c.set_first_seq(anyU64());
        if (!coin())
            return m; // no scene at all: the emitter must leave the key out too
        auto& scene = *c.mutable_scene();
        for (int i = count(max_objects); i > 0; --i) {
            auto& o = *scene.add_objects();
            o.set_id(anyI32());
            if (coin()) {
                auto& shape = *o.mutable_shape();
                shape.set_kind(static_cast<v1::ShapeKind>(anyEnum(3)));
                shape.set_radius(anyDouble());
                shape.set_half_height(anyDouble());
                if (coin())
                    vec3(*shape.mutable_half_extents());
            }
            if (coin())
                pose(*o.mutable_world_from_object());
            o.set_mu_max(anyDouble());
        }
        return m;
    }

    double anyDouble() {
        static const double kEdges[] = {0.0,
                                        -0.0,
                                        std::numeric_limits<double>::quiet_NaN(),
                                        -std::numeric_limits<double>::quiet_NaN(),
                                        std::numeric_limits<double>::infinity(),
                                        -std::numeric_limits<double>::infinity(),
                                        std::numeric_limits<double>::max(),
                                        -std::numeric_limits<double>::max(),
                                        std::numeric_limits<double>::min(),
                                        std::numeric_limits<double>::denorm_min(),
                                        -std::numeric_limits<double>::denorm_min(),
                                        std::numeric_limits<double>::epsilon(),
                                        1e15,
                                        1e16,
                                        1e17,
                                        123456789012345678.0,
                                        1e-4,
                                        1e-5,
                                        0.1 + 0.2,
                                        1.0 / 3.0,
                                        1.0,
                                        -1.0,
                                        0.5,
                                        9007199254740993.0,
                                        1e300,
                                        1e-300,
                                        2.2250738585072009e-308};
        switch (std::uniform_int_distribution<int>(0, 5)(rng_)) {
        case 0:
            return kEdges[std::uniform_int_distribution<std::size_t>(0,
                                                                     std::size(kEdges) - 1)(rng_)];
        case 1: // any bit pattern: subnormals, NaN payloads, every exponent
            return std::bit_cast<double>(rng_());
        case 2: // any decimal magnitude
            return std::uniform_real_distribution<double>(-1.0, 1.0)(rng_) *
                   std::pow(10.0, std::uniform_int_distribution<int>(-320, 300)(rng_));
        case 3: // short decimals, which %.15g already prints exactly
            return static_cast<double>(std::uniform_int_distribution<int>(-99999, 99999)(rng_)) /
                   1000.0;
        default: // what a hand model produces: centimetres and radians
            return std::uniform_real_distribution<double>(-0.2, 0.2)(rng_);
        }
    }

private:
    bool coin() { return std::uniform_int_distribution<int>(0, 4)(rng_) != 0; }
    int count(int max) { return std::uniform_int_distribution<int>(0, max)(rng_); }
    std::uint64_t anyU64() {
        switch (count(3)) {
        case 0:
            return 0;
        case 1:
            return std::numeric_limits<std::uint64_t>::max();
        default:
            return rng_() >> count(63);
        }
    }
    std::int64_t anyI64() {
        switch (count(3)) {
        case 0:
            return std::numeric_limits<std::int64_t>::min();
        case 1:
            return std::numeric_limits<std::int64_t>::max();
        default:
            return static_cast<std::int64_t>(rng_()) >> count(63);
        }
    }
    std::int32_t anyI32() {
        return count(1) ? static_cast<std::int32_t>(rng_())
                        : std::uniform_int_distribution<std::int32_t>(-2, 20)(rng_);
    }
    // Named values mostly, sometimes one the .proto does not name (an open proto3 enum).
    int anyEnum(int max) {
        return count(5) ? count(max) : std::uniform_int_distribution<int>(-5, 300)(rng_);
    }

    void vec3(v1::Vec3& v) {
        v.set_x(anyDouble());
        v.set_y(anyDouble());
        v.set_z(anyDouble());
    }
    void pose(v1::Pose& p) {
        if (coin())
            vec3(*p.mutable_position());
        if (coin()) {
            auto& q = *p.mutable_orientation();
            q.set_w(anyDouble());
            q.set_x(anyDouble());
            q.set_y(anyDouble());
            q.set_z(anyDouble());
        }
    }
    void timing(v1::SampleTiming& t) {
        t.set_valid(count(1) == 1);
        t.set_sample_monotonic_ns(anyI64());
        t.set_age_ns(anyI64());
    }
    void hand(v1::HandState& h) {
        for (int i = count(21); i > 0; --i)
            h.add_joint_angles(anyDouble());
        if (coin())
            pose(*h.mutable_world_from_wrist());
        for (int i = count(21); i > 0; --i)
            pose(*h.add_bones());
    }
    void sensor(v1::SensorFrame& s) {
        s.set_index(anyI32());
        s.set_state(static_cast<v1::SensorState>(anyEnum(3)));
        s.set_transition(static_cast<v1::Transition>(anyEnum(9)));
        s.set_object_id(anyI32());
        for (auto* v : {s.mutable_measured_centre(), s.mutable_corrected_centre(),
                        s.mutable_displayed_centre(), s.mutable_normal(), s.mutable_ft()})
            vec3(*v);
        if (!coin())
            s.clear_normal();
        if (!coin())
            s.clear_ft();
        s.set_fc(anyDouble());
        s.set_fn(anyDouble());
        s.set_ft_norm(anyDouble());
        s.set_mu(anyDouble());
        s.set_residual_penetration(anyDouble());
    }
    void object(v1::ObjectFrame& o) {
        o.set_id(anyI32());
        if (coin())
            pose(*o.mutable_world_from_object());
        if (coin())
            vec3(*o.mutable_linear_increment());
        if (coin())
            vec3(*o.mutable_angular_increment());
        o.set_grasp(static_cast<v1::GraspState>(anyEnum(3)));
        o.set_hand(count(3) == 0 ? static_cast<std::uint32_t>(rng_())
                                 : static_cast<std::uint32_t>(count(1)));
    }

    std::mt19937_64 rng_;
};

bool sameDouble(double a, double b) {
    return (std::isnan(a) && std::isnan(b)) ||
           std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// protobuf's JSON parser reads "-0" as +0, so after JsonStringToMessage the sign of a zero
// cannot be checked; the printed "-0" is (byte equality, and strtod in EveryFormatted...).
bool sameParsedDouble(double a, double b) {
    return sameDouble(a, b) || (a == 0.0 && b == 0.0);
}

// Field by field, doubles by their bits except a zero's sign, NaN equal to NaN.
void expectSameBits(const Message& a, const Message& b, const std::string& path) {
    const auto* d = a.GetDescriptor();
    const auto* ra = a.GetReflection();
    const auto* rb = b.GetReflection();
    for (int i = 0; i < d->field_count(); ++i) {
        const FieldDescriptor* f = d->field(i);
        const std::string where = path + "." + f->name();
        if (f->is_repeated()) {
            const int n = ra->FieldSize(a, f);
            ASSERT_EQ(n, rb->FieldSize(b, f)) << where;
            for (int k = 0; k < n; ++k) {
                const std::string at = where + "[" + std::to_string(k) + "]";
                if (f->type() == FieldDescriptor::TYPE_MESSAGE)
                    expectSameBits(ra->GetRepeatedMessage(a, f, k), rb->GetRepeatedMessage(b, f, k),
                                   at);
                else if (f->type() == FieldDescriptor::TYPE_DOUBLE)
                    EXPECT_TRUE(sameParsedDouble(ra->GetRepeatedDouble(a, f, k),
                                                 rb->GetRepeatedDouble(b, f, k)))
                        << at << ": " << ra->GetRepeatedDouble(a, f, k) << " vs "
                        << rb->GetRepeatedDouble(b, f, k);
                else
                    FAIL() << "unexpected repeated type at " << at;
            }
            continue;
        }
        switch (f->cpp_type()) {
        case FieldDescriptor::CPPTYPE_MESSAGE:
            ASSERT_EQ(ra->HasField(a, f), rb->HasField(b, f)) << where;
            if (ra->HasField(a, f))
                expectSameBits(ra->GetMessage(a, f), rb->GetMessage(b, f), where);
            break;
        case FieldDescriptor::CPPTYPE_DOUBLE:
            EXPECT_TRUE(sameParsedDouble(ra->GetDouble(a, f), rb->GetDouble(b, f)))
                << where << ": " << ra->GetDouble(a, f) << " vs " << rb->GetDouble(b, f);
            break;
        case FieldDescriptor::CPPTYPE_ENUM:
            EXPECT_EQ(ra->GetEnumValue(a, f), rb->GetEnumValue(b, f)) << where;
            break;
        case FieldDescriptor::CPPTYPE_INT32:
            EXPECT_EQ(ra->GetInt32(a, f), rb->GetInt32(b, f)) << where;
            break;
        case FieldDescriptor::CPPTYPE_INT64:
            EXPECT_EQ(ra->GetInt64(a, f), rb->GetInt64(b, f)) << where;
            break;
        case FieldDescriptor::CPPTYPE_UINT64:
            EXPECT_EQ(ra->GetUInt64(a, f), rb->GetUInt64(b, f)) << where;
            break;
        case FieldDescriptor::CPPTYPE_UINT32:
            EXPECT_EQ(ra->GetUInt32(a, f), rb->GetUInt32(b, f)) << where;
            break;
        case FieldDescriptor::CPPTYPE_BOOL:
            EXPECT_EQ(ra->GetBool(a, f), rb->GetBool(b, f)) << where;
            break;
        default:
            FAIL() << "unexpected field type at " << where;
        }
    }
}

// One frame through both printers: identical bytes, equal JSON values, and the fast text
// parsed back by protobuf is the frame, bit for bit.
void checkFrame(const v1::Frame& f) {
    const std::string reference = handlog::reflectionJson(f);
    ASSERT_NE(reference, "{}");
    const std::string ours = fast(f);
    EXPECT_EQ(ours, reference);
    const auto a = nlohmann::json::parse(ours);
    const auto b = nlohmann::json::parse(reference);
    EXPECT_EQ(a, b);
    v1::Frame back;
    const auto status = google::protobuf::util::JsonStringToMessage(ours, &back);
    ASSERT_TRUE(status.ok()) << status.ToString() << "\n" << ours;
    expectSameBits(f, back, "frame");
}

} // namespace

TEST(FrameJson, EmitterKnowsTheFrameOfThisProto) {
    std::string why;
    EXPECT_TRUE(handlog::frameJsonMatchesSchema(&why)) << why;
}

TEST(FrameJson, RecordedFramesPrintAsProtobufPrintsThem) {
    const auto frames = recordedFrames();
    ASSERT_GE(frames.size(), 30u);
    for (const auto& f : frames) {
        ASSERT_EQ(f.sensors_size(), 15);
        checkFrame(f);
    }
}

TEST(FrameJson, PartialFramesOfEachSubscription) {
    // What handlog --contents sensors,objects receives: the hands and joints absent.
    for (auto f : recordedFrames()) {
        f.clear_measured();
        f.clear_openxr_joints();
        checkFrame(f);
        f.clear_sensors();
        f.clear_glove();
        checkFrame(f);
    }
    checkFrame(v1::Frame{});
}

// The reflection printer is slow in the sanitizer build (Debug, instrumented): fewer frames.
#ifdef HANDD_ASAN
constexpr int kFuzzFrames = 250;
#else
constexpr int kFuzzFrames = 1500;
#endif

TEST(FrameJson, RandomisedEdgeValueFrames) {
    FrameFuzzer fuzz(20240611);
    for (int i = 0; i < kFuzzFrames; ++i) {
        SCOPED_TRACE("frame " + std::to_string(i));
        checkFrame(fuzz.frame());
        if (HasFatalFailure())
            return;
    }
}

TEST(FrameJson, NumberFormsOfTheCanonicalMapping) {
    const std::pair<double, const char*> cases[] = {
        {0.0, "0"},
        {-0.0, "-0"},
        {0.1, "0.1"},
        {1.0 / 3.0, "0.33333333333333331"},
        {0.1 + 0.2, "0.30000000000000004"},
        {1e15, "1e+15"},
        {123456789012345.0, "123456789012345"},
        {1e-5, "1e-05"},
        {1e-4, "0.0001"},
        {123456789012345678.0, "1.2345678901234568e+17"},
        {5e-324, "4.94065645841247e-324"},
        {std::numeric_limits<double>::max(), "1.7976931348623157e+308"},
        {std::numeric_limits<double>::infinity(), "\"Infinity\""},
        {-std::numeric_limits<double>::infinity(), "\"-Infinity\""},
        {std::numeric_limits<double>::quiet_NaN(), "\"NaN\""},
    };
    for (const auto& [value, text] : cases) {
        std::string out;
        handlog::appendJsonDouble(value, out);
        EXPECT_EQ(out, text) << value;
        v1::Vec3 v;
        v.set_x(value);
        EXPECT_EQ(handlog::reflectionJson(v), std::string("{\"x\":") + text + ",\"y\":0,\"z\":0}");
    }
}

TEST(FrameJson, EveryFormattedDoubleReadsBack) {
    FrameFuzzer fuzz(7);
    for (int i = 0; i < 200000; ++i) {
        const double v = fuzz.anyDouble();
        if (!std::isfinite(v))
            continue;
        std::string out;
        handlog::appendJsonDouble(v, out);
        const double back = std::strtod(out.c_str(), nullptr);
        ASSERT_TRUE(sameDouble(v, back)) << out;
        ASSERT_LE(out.size(), 24u) << out;
    }
}

// One SceneChanged through both printers, as checkFrame() does a frame.
void checkSceneChanged(const v1::ServerMessage& m) {
    const std::string reference = handlog::reflectionJson(m);
    ASSERT_NE(reference, "{}");
    std::string ours;
    handlog::appendJsonLine(m, ours); // the emitter, as handlog takes it
    EXPECT_EQ(ours, reference);
    EXPECT_EQ(nlohmann::json::parse(ours), nlohmann::json::parse(reference));
    v1::ServerMessage back;
    const auto status = google::protobuf::util::JsonStringToMessage(ours, &back);
    ASSERT_TRUE(status.ok()) << status.ToString() << "\n" << ours;
    expectSameBits(m, back, "message");
}

TEST(SceneChangedJson, EmitterKnowsTheEventOfThisProto) {
    std::string why;
    EXPECT_TRUE(handlog::sceneChangedJsonMatchesSchema(&why)) << why;
}

TEST(SceneChangedJson, RandomisedEdgeValueEvents) {
    FrameFuzzer fuzz(20261225);
    for (int i = 0; i < kFuzzFrames / 5; ++i) {
        SCOPED_TRACE("event " + std::to_string(i));
        checkSceneChanged(fuzz.sceneChanged(40));
        if (HasFatalFailure())
            return;
    }
    // An empty scene, and the fields at their defaults.
    v1::ServerMessage m;
    m.mutable_event()->mutable_scene_changed()->mutable_scene();
    checkSceneChanged(m);
    m.mutable_event()->mutable_scene_changed()->mutable_scene()->add_objects();
    checkSceneChanged(m);
}

// What the daemon sends: a scene of spheres, boxes and cylinders as a load gives them.
TEST(SceneChangedJson, ASceneAsTheDaemonSendsIt) {
    v1::ServerMessage m;
    auto& c = *m.mutable_event()->mutable_scene_changed();
    m.mutable_event()->set_monotonic_ns(1'766'000'000'000'000'000);
    c.set_first_seq(123'456);
    for (int i = 0; i < 300; ++i) {
        auto& o = *c.mutable_scene()->add_objects();
        o.set_id(i + 1);
        o.mutable_shape()->set_kind(static_cast<v1::ShapeKind>(1 + i % 3));
        o.mutable_shape()->set_radius(0.02);
        if (i % 3 == 1)
            o.mutable_shape()->set_half_height(0.05);
        if (i % 3 == 2) {
            auto& h = *o.mutable_shape()->mutable_half_extents();
            h.set_x(0.03);
            h.set_y(0.01 * (i % 7));
            h.set_z(0.2);
        }
        auto& p = *o.mutable_world_from_object();
        p.mutable_position()->set_x(1.0 + 0.05 * (i % 32));
        p.mutable_position()->set_y(-0.25 * (i / 32));
        p.mutable_orientation()->set_w(1.0);
        o.set_mu_max(0.5);
    }
    checkSceneChanged(m);
}

TEST(FrameJson, OtherMessagesGoThroughReflection) {
    v1::ServerMessage m;
    auto& e = *m.mutable_event();
    e.set_monotonic_ns(-7);
    e.mutable_frames_dropped()->set_count(3);
    std::string line;
    handlog::appendJsonLine(m, line);
    EXPECT_EQ(line, handlog::reflectionJson(m));
    EXPECT_NE(line.find("\"framesDropped\":{\"count\":\"3\""), std::string::npos) << line;
}
