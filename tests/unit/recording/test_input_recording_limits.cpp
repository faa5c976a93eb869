// Recordings checked before use: declared sizes against the file, values against bounds.
// links: handd_runtime handd_recording_input handd_messages handd_config
#include <cmath>
#include <cstring>
#include <fstream>

#include <gtest/gtest.h>

#include "daemon/runtime/model_record.hpp"
#include "daemon/runtime/recording_check.hpp"
#include "model/hand.hpp"
#include "recording/input/input_format.hpp"
#include "recording/input/input_reader.hpp"
#include "recording/input/input_recording.hpp"
#include "tests/unit/harness/sim_recording_header.hpp"

using namespace handd;
using namespace handd::recording;

namespace {

std::string header() {
    return handd::testing::simRecordingHeader();
}

std::string write(const std::string& name, const std::string& bytes) {
    const std::string path = ::testing::TempDir() + name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
}

std::string tick(std::uint64_t n) {
    return encodeRecord(RecordType::Tick, encodeTick(TickRecord{n, 0.001 * n, 1000, 0, 0}));
}

} // namespace

TEST(RecordingLimits, A4GiBBlockIsAClearErrorNotAnAllocation) {
    std::string bytes = header() + tick(1);
    bytes += '\x01'; // a glove record declaring 0xffffffff bytes
    bytes += std::string("\xff\xff\xff\xff", 4);
    bytes += std::string(100, '\0');
    const std::string path = write("rec_4g.handdrec", bytes);
    try {
        loadInputRecording(path);
        FAIL() << "loaded";
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(path + ": record at offset"), std::string::npos) << what;
        EXPECT_NE(what.find("4294967295 bytes"), std::string::npos) << what;
    }
}

TEST(RecordingLimits, AHeaderBlockPastTheFileIsTruncated) {
    std::string bytes = header();
    bytes[10] = '\x00';
    bytes[11] = '\xf0'; // 61440 declared, a few dozen present
    const std::string path = write("rec_hdr.handdrec", bytes);
    EXPECT_THROW(InputRecordingReader reader(path), std::runtime_error);
}

TEST(RecordingLimits, ARecordCutShortIsTheEndNotAnError) {
    std::string bytes = header() + tick(1) + tick(2);
    const std::string last = tick(3);
    bytes += last.substr(0, last.size() - 4); // a crash mid-record
    const auto rec = loadInputRecording(write("rec_cut.handdrec", bytes));
    EXPECT_TRUE(rec.truncated);
    EXPECT_EQ(rec.steps.size(), 2u);
}

TEST(RecordingLimits, NaNHandLimitsAreRefusedNamingTheKey) {
    model::HandGeometry hand = model::HandGeometry::defaults();
    hand.fingers[1].limits[2].upper = std::nan("");
    std::string bytes =
        header() + encodeRecord(RecordType::Hand, runtime::encodeHand(hand)) + tick(1);
    const auto rec = loadInputRecording(write("rec_nan.handdrec", bytes));
    const std::string problem = runtime::recordingProblem(rec);
    EXPECT_NE(problem.find("hand record"), std::string::npos) << problem;
    EXPECT_NE(problem.find("finger.index.flex1"), std::string::npos) << problem;
    hand.fingers[1].limits[2].upper = 1.0;
    bytes = header() + encodeRecord(RecordType::Hand, runtime::encodeHand(hand)) + tick(1);
    EXPECT_EQ(runtime::recordingProblem(loadInputRecording(write("rec_ok.handdrec", bytes))), "");
}

TEST(RecordingLimits, AbsurdTickRateAndSamplesAreRefused) {
    InputRecordingHeader h;
    h.glove_layout = "cyberglove22";
    h.channel_count = 22;
    h.tick_rate_hz = 1e9;
    auto rec = loadInputRecording(write("rec_rate.handdrec", encodeHeader(h) + tick(1)));
    EXPECT_NE(runtime::recordingProblem(rec).find("tick_rate_hz"), std::string::npos);
    drivers::GloveSample g;
    g.seq = 1;
    g.channel_count = 22;
    g.channels[5] = std::numeric_limits<double>::infinity();
    rec = loadInputRecording(
        write("rec_glove.handdrec", header() + encodeRecord(RecordType::Glove, encodeGlove(g))));
    EXPECT_NE(runtime::recordingProblem(rec).find("glove sample 1: channel 5"), std::string::npos);
}
