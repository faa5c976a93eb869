// Recordings made before two hands: a one-hand recording of fe1ca2a replays to its frames of
// then, field by field; a two-hand run of the real handd replays bit for bit.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <gtest/gtest.h>

#include "handd/v1/handd.pb.h"
#include "tests/integration/frame_analysis.hpp"

namespace {

// The loop at normal priority: on a host whose cores other tests' real-time loops keep busy, a
// SCHED_FIFO loop of this run could starve its recording's writer past the stop's budget.
const std::string kNoRealtime = " --realtime-priority 0";

using handd::testing::runHandd;
using handd::testing::slurp;
namespace pb = google::protobuf;

std::vector<handd::v1::Frame> frames(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    pb::io::IstreamInputStream raw(&in);
    pb::io::CodedInputStream coded(&raw);
    coded.SetTotalBytesLimit(1 << 30);
    std::vector<handd::v1::Frame> out;
    std::uint32_t size = 0;
    while (coded.ReadVarint32(&size)) {
        std::string bytes;
        if (!coded.ReadString(&bytes, static_cast<int>(size)))
            break;
        out.emplace_back();
        EXPECT_TRUE(out.back().ParseFromString(bytes));
    }
    return out;
}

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
std::uint64_t digest(handd::v1::Frame frame, const std::set<std::string>& known) {
    frame.set_tick_wall_ns(0);
    project(frame, known);
    std::string bytes;
    frame.SerializeToString(&bytes);
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

constexpr const char* kRecording = HANDD_TEST_DATA "/one-hand-v1.rec";
constexpr const char* kDigests = HANDD_TEST_DATA "/one-hand-v1.digests";

struct Reference {
    std::set<std::string> fields;
    std::vector<std::uint64_t> digests;
};

Reference readReference() {
    Reference r;
    std::ifstream in(kDigests);
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("field ", 0) == 0)
            r.fields.insert(line.substr(6));
        else if (line.rfind("frame ", 0) == 0)
            r.digests.push_back(std::stoull(line.substr(6), nullptr, 16));
    }
    return r;
}

} // namespace

// HANDD_WRITE_DIGESTS=FRAMES (a --record-frames file of the recording's replay by the handd of
// the recording) writes the reference: how tests/data/one-hand-v1.digests was made, with the
// handd of fe1ca2a.
TEST(ReplayCompat, AOneHandRecordingOfBeforeReplaysToTheFramesOfThenFieldByField) {
    if (const char* source = std::getenv("HANDD_WRITE_DIGESTS")) {
        std::set<std::string> fields;
        fieldsOf(handd::v1::Frame::descriptor(), fields);
        std::ofstream out(kDigests);
        out << "# one-hand-v1.rec replayed by handd fe1ca2a (--record-frames), each frame's "
               "FNV-1a 64 with tick_wall_ns 0, over the fields a Frame had then\n";
        for (const auto& f : fields)
            out << "field " << f << "\n";
        char hex[32];
        for (const auto& frame : frames(source)) {
            std::snprintf(hex, sizeof hex, "%016llx",
                          static_cast<unsigned long long>(digest(frame, fields)));
            out << "frame " << hex << "\n";
        }
        GTEST_SKIP() << "wrote " << kDigests;
    }
    const Reference ref = readReference();
    ASSERT_GT(ref.fields.size(), 20u);
    ASSERT_GT(ref.digests.size(), 300u);
    const std::string dir = ::testing::TempDir();
    const std::string out = dir + "compat.frames", log = dir + "compat.log";
    ASSERT_EQ(runHandd(std::string("--glove replay:") + kRecording +
                           " --tracker replay:" + kRecording + " --record-frames " + out +
                           " --listen unix:" + dir + "compat.sock --realtime-priority 0",
                       log),
              0)
        << slurp(log);
    const auto replayed = frames(out);
    ASSERT_EQ(replayed.size(), ref.digests.size());
    std::size_t differ = 0, first = replayed.size();
    for (std::size_t i = 0; i < replayed.size(); ++i)
        if (digest(replayed[i], ref.fields) != ref.digests[i]) {
            ++differ;
            first = std::min(first, i);
        }
    EXPECT_EQ(differ, 0u) << "first differing frame: " << first;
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
    auto live = frames(a), replayed = frames(b);
    ASSERT_GT(live.size(), 500u);
    ASSERT_EQ(replayed.size(), live.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < live.size(); ++i) {
        live[i].set_tick_wall_ns(0);
        replayed[i].set_tick_wall_ns(0);
        differ += live[i].SerializeAsString() != replayed[i].SerializeAsString();
    }
    EXPECT_EQ(differ, 0u);
}
