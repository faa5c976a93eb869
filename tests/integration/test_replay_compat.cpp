// Recordings made before two hands: a one-hand recording of fe1ca2a replays to its frames of
// then, field by field (the corrected posture within a tolerance); a two-hand run of the real
// handd replays bit for bit.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

#include <gtest/gtest.h>

#include "handd/v1/handd.pb.h"
#include "tests/integration/frame_analysis.hpp"

namespace {

// The loop at normal priority: on a host whose cores other tests' real-time loops keep busy, a
// SCHED_FIFO loop of this run could starve its recording's writer past the stop's budget.
const std::string kNoRealtime = " --realtime-priority 0";

using handd::testing::readFrames;
using handd::testing::runHandd;
using handd::testing::slurp;
namespace pb = google::protobuf;

// Every field of the messages a Frame holds, by full name: what a frame had when the digests
// were written.
void fieldsOf(const pb::Descriptor* d, std::set<std::string>& out) {
    for (int i = 0; i < d->field_count(); ++i) {
        const pb::FieldDescriptor* f = d->field(i);
        if (!out.insert(f->full_name()).second)
            continue;
        if (f->message_type() != nullptr)
            fieldsOf(f->message_type(), out);
    }
}

// The message with only the fields of `known`, recursively: a field added since (a frame's
// `hands`) is not what the recording's frames of then had.
void project(pb::Message& m, const std::set<std::string>& known) {
    const pb::Reflection* r = m.GetReflection();
    std::vector<const pb::FieldDescriptor*> set;
    r->ListFields(m, &set);
    for (const pb::FieldDescriptor* f : set) {
        if (known.count(f->full_name()) == 0) {
            r->ClearField(&m, f);
            continue;
        }
        if (f->cpp_type() != pb::FieldDescriptor::CPPTYPE_MESSAGE)
            continue;
        if (f->is_repeated()) {
            for (int i = 0; i < r->FieldSize(m, f); ++i)
                project(*r->MutableRepeatedMessage(&m, f, i), known);
        } else {
            project(*r->MutableMessage(&m, f), known);
        }
    }
}

// FNV-1a of a frame's bytes, wall time cleared (the one field a replay cannot repeat).
std::uint64_t fnv(const handd::v1::Frame& frame) {
    std::string bytes;
    frame.SerializeToString(&bytes);
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

std::uint64_t digest(handd::v1::Frame frame, const std::set<std::string>& known) {
    frame.set_tick_wall_ns(0);
    project(frame, known);
    return fnv(frame);
}

// The digest without what the corrected posture shows (withoutCorrectedPosture()); everything
// else (the contact model's states, forces, corrected centres, objects; the residual
// penetrations and limit flags) is the same.
std::uint64_t contactDigest(const handd::v1::Frame& frame, const std::set<std::string>& known) {
    return digest(handd::testing::withoutCorrectedPosture(frame), known);
}

bool corrects(const handd::v1::Frame& f) {
    const auto& a = f.corrected().joint_angles();
    const auto& m = f.measured().joint_angles();
    return !std::equal(a.begin(), a.end(), m.begin(), m.end());
}

constexpr const char* kRecording = HANDD_TEST_DATA "/one-hand-v1.rec";
constexpr const char* kDigests = HANDD_TEST_DATA "/one-hand-v1.digests";

// One frame of then: its digest, the digest without the corrected posture, and the corrected
// joint angles when the posture correction moved any.
struct Then {
    std::uint64_t whole = 0;
    std::uint64_t contact = 0;
    std::vector<double> angles;
};

struct Reference {
    std::set<std::string> fields;
    std::vector<Then> frames;
};

Reference readReference() {
    Reference r;
    std::ifstream in(kDigests);
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("field ", 0) == 0) {
            r.fields.insert(line.substr(6));
        } else if (line.rfind("frame ", 0) == 0) {
            std::istringstream words(line.substr(6));
            std::string whole, contact;
            words >> whole >> contact;
            // (A reference of before the posture's tolerance has the whole digest alone.)
            Then t{std::stoull(whole, nullptr, 16),
                   contact.empty() ? 0 : std::stoull(contact, nullptr, 16),
                   {}};
            for (double a; words >> a;)
                t.angles.push_back(a);
            r.frames.push_back(t);
        }
    }
    return r;
}

} // namespace

// The posture correction's root finds became closed-form after fe1ca2a (docs/model-hand.md,
// "Root finds"): they end 5 um clear of the object, where the refinement of then ended anywhere
// from 0 to 10 um clear. A corrected joint then moves by up to some 1e-3 rad (8.7e-4 rad in this
// recording), a displayed centre by some 20 um; nothing else in a frame changed.
constexpr double kAngleTolerance = 2e-3; // rad

// HANDD_WRITE_DIGESTS=FRAMES (a --record-frames file of the recording's replay by the handd of
// the recording) writes the reference: how tests/data/one-hand-v1.digests was made, from the
// frames that the handd of fe1ca2a replayed (those of f2404a8, bit for bit the same).
TEST(ReplayCompat, AOneHandRecordingOfBeforeReplaysToTheFramesOfThenFieldByField) {
    if (const char* source = std::getenv("HANDD_WRITE_DIGESTS")) {
        // The fields a Frame had then: the reference's own list, once there is one.
        std::set<std::string> fields = readReference().fields;
        if (fields.empty())
            fieldsOf(handd::v1::Frame::descriptor(), fields);
        std::ofstream out(kDigests);
        out << "# one-hand-v1.rec replayed by handd fe1ca2a (--record-frames): each frame's "
               "FNV-1a 64 with tick_wall_ns 0 over the fields a Frame had then, the same without "
               "the corrected posture (corrected, openxr_joints, sensors.displayed_centre), and "
               "the corrected joint angles where they differ from the measured ones\n";
        for (const auto& f : fields)
            out << "field " << f << "\n";
        char text[64];
        for (const auto& frame : readFrames(source)) {
            std::snprintf(text, sizeof text, "%016llx %016llx",
                          static_cast<unsigned long long>(digest(frame, fields)),
                          static_cast<unsigned long long>(contactDigest(frame, fields)));
            out << "frame " << text;
            if (corrects(frame)) {
                for (double a : frame.corrected().joint_angles()) {
                    std::snprintf(text, sizeof text, " %.17g", a);
                    out << text;
                }
            }
            out << "\n";
        }
        GTEST_SKIP() << "wrote " << kDigests;
    }
    const Reference ref = readReference();
    ASSERT_GT(ref.fields.size(), 20u);
    ASSERT_GT(ref.frames.size(), 300u);
    const std::string dir = ::testing::TempDir();
    const std::string out = dir + "compat.frames", log = dir + "compat.log";
    ASSERT_EQ(runHandd(std::string("--glove replay:") + kRecording +
                           " --tracker replay:" + kRecording + " --record-frames " + out +
                           " --listen unix:" + dir + "compat.sock --realtime-priority 0",
                       log),
              0)
        << slurp(log);
    const auto replayed = readFrames(out);
    ASSERT_EQ(replayed.size(), ref.frames.size());
    // Each frame is then's bit for bit, or differs only in the corrected posture, by less than
    // the tolerance.
    std::size_t same = 0, corrected = 0, differ = 0, first = replayed.size();
    double worst = 0.0;
    for (std::size_t i = 0; i < replayed.size(); ++i) {
        const Then& then = ref.frames[i];
        // The palm and metacarpal joints as they were made then (the digests' handd).
        if (digest(handd::testing::withOpenXrJointsOfBefore(replayed[i]), ref.fields) ==
            then.whole) {
            ++same;
            continue;
        }
        bool ok = contactDigest(replayed[i], ref.fields) == then.contact &&
                  then.angles.size() ==
                      static_cast<std::size_t>(replayed[i].corrected().joint_angles_size());
        for (std::size_t j = 0; ok && j < then.angles.size(); ++j) {
            const double d = std::abs(replayed[i].corrected().joint_angles(static_cast<int>(j)) -
                                      then.angles[j]);
            worst = std::max(worst, d);
            ok = d <= kAngleTolerance;
        }
        if (ok) {
            ++corrected;
        } else {
            ++differ;
            first = std::min(first, i);
        }
    }
    EXPECT_EQ(differ, 0u) << "first differing frame: " << first;
    // The recording's frames of contact are the ones that moved: the test compares something.
    EXPECT_GT(same, 50u);
    EXPECT_GT(corrected, 100u);
    EXPECT_LT(worst, kAngleTolerance);
    std::printf("%zu frames as then, %zu with the corrected posture within %.4f rad (largest "
                "difference %.2e rad)\n",
                same, corrected, kAngleTolerance, worst);
}

// Two [[hand]] tables of simulated devices, each hand its own scenario: recorded (version 2)
// and replayed, every frame bit for bit.
TEST(ReplayCompat, ATwoHandRunReplaysBitForBit) {
    const std::string dir = ::testing::TempDir();
    const std::string config = dir + "two_hands.toml", rec = dir + "two_hands.rec";
    std::ofstream(config) << "[[hand]]\nside = \"right\"\nglove = \"sim:roll-sphere\"\n"
                             "tracker = \"sim:roll-sphere\"\n"
                             "[[hand]]\nside = \"left\"\nglove = \"sim:press-release?side=left\"\n"
                             "tracker = \"sim:press-release?side=left\"\n";
    const std::string a = dir + "two_a.frames", b = dir + "two_b.frames";
    ASSERT_EQ(runHandd("--config " + config + " --duration 1 --record-input " + rec +
                           " --record-frames " + a + " --listen unix:" + dir + "two_a.sock" +
                           kNoRealtime,
                       dir + "two_a.log"),
              0)
        << slurp(dir + "two_a.log");
    ASSERT_EQ(slurp(rec).substr(8, 2), std::string("\x02\x00", 2)) << "format version 2";
    ASSERT_EQ(runHandd("--glove replay:" + rec + " --tracker replay:" + rec + " --record-frames " +
                           b + " --listen unix:" + dir + "two_b.sock" + kNoRealtime,
                       dir + "two_b.log"),
              0)
        << slurp(dir + "two_b.log");
    auto live = readFrames(a), replayed = readFrames(b);
    // About a second at 1 kHz; a loaded host under ASan ticks fewer (460 seen), never none.
    ASSERT_GT(live.size(), 200u);
    ASSERT_EQ(replayed.size(), live.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < live.size(); ++i) {
        live[i].set_tick_wall_ns(0);
        replayed[i].set_tick_wall_ns(0);
        differ += live[i].SerializeAsString() != replayed[i].SerializeAsString();
    }
    EXPECT_EQ(differ, 0u);
}
