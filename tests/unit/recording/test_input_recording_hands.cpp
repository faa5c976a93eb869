// Input recordings of two hands (version 2) beside those of one (version 1, unchanged).
// links: handd_recording_input
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "recording/input/input_reader.hpp"
#include "recording/input/input_recording.hpp"
#include "recording/input/input_writer.hpp"

using namespace handd::drivers;
using namespace handd::recording;

namespace {

InputRecordingHeader header(bool two) {
    InputRecordingHeader h;
    h.glove_spec = "cyberglove:/dev/a";
    h.glove_layout = "cyberglove22";
    h.channel_count = 22;
    h.tracker_spec = "flock:/dev/f?birds=2&bird=1";
    h.tick_rate_hz = 1000.0;
    h.scene_source = "scene.toml";
    if (two)
        h.more_hands.push_back({"5dt:/dev/b?model=5", "5dt5", 5, "flock:/dev/f?birds=2&bird=2"});
    return h;
}

GloveSample glove(std::uint64_t seq, double base) {
    GloveSample s;
    s.seq = seq;
    s.device_time_ns = 1000 * static_cast<std::int64_t>(seq);
    s.channel_count = 5;
    for (int i = 0; i < 5; ++i)
        s.channels[static_cast<std::size_t>(i)] = base + 1.0 / 3.0 * i;
    return s;
}

TrackerSample tracker(std::uint64_t seq, double x) {
    TrackerSample s;
    s.seq = seq;
    s.device_time_ns = 7 * static_cast<std::int64_t>(seq);
    s.position = {x, 0.2, 0.3};
    return s;
}

std::string slurp(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::uint16_t versionOf(const std::string& bytes) {
    return static_cast<std::uint16_t>(static_cast<unsigned char>(bytes[8]) |
                                      (static_cast<unsigned char>(bytes[9]) << 8));
}

} // namespace

// One hand: the version and the header block of before, byte for byte (the block's fields
// in their order and nothing after them), and ticks of 40 bytes.
TEST(InputRecordingHands, OneHandIsVersionOneAsBefore) {
    const std::string bytes = encodeHeader(header(false));
    EXPECT_EQ(versionOf(bytes), 1);
    const std::size_t block = static_cast<unsigned char>(bytes[10]);
    const std::size_t strings = 2 + 17 + 2 + 12 + 2 + 27 + 2 + 10;
    EXPECT_EQ(block, strings + 2 + 8);
    EXPECT_EQ(encodeTick(TickRecord{9, 0.5, 77, 3, 4}).size(), 40u);
    TickRecord t;
    ASSERT_TRUE(decodeTick(encodeTick(TickRecord{9, 0.5, 77, 3, 4}), t));
    EXPECT_EQ(t.hands, 1);
    EXPECT_EQ(t.glove_seq_1, 0u);
}

TEST(InputRecordingHands, TwoHandsRoundTripEveryHandsDevicesSamplesAndTicks) {
    const std::string file = ::testing::TempDir() + "two_hands.rec";
    {
        InputRecordingWriter w(file, header(true));
        w.write(RecordType::Glove, encodeGlove(glove(1, 10.0)));
        w.write(RecordType::HandGlove, encodeOfHand(1, encodeGlove(glove(1, 20.0))));
        w.write(RecordType::HandGlove, encodeOfHand(1, encodeGlove(glove(2, 30.0))));
        w.write(RecordType::Tracker, encodeTracker(tracker(1, 0.1)));
        w.write(RecordType::HandTracker, encodeOfHand(1, encodeTracker(tracker(5, -0.4))));
        w.write(RecordType::HandGeometry, encodeOfHand(1, "hand 1 bytes"));
        TickRecord tick{1, 0.001, 123, 1, 1, 2, 5, 2};
        w.write(RecordType::Tick, encodeTick(tick));
        ASSERT_TRUE(w.flush());
    }
    EXPECT_EQ(versionOf(slurp(file)), 2);
    const InputRecording r = loadInputRecording(file);
    EXPECT_EQ(r.header.handCount(), 2);
    ASSERT_EQ(r.header.more_hands.size(), 1u);
    EXPECT_EQ(r.header.more_hands[0], header(true).more_hands[0]);
    EXPECT_EQ(r.header.tracker_spec, "flock:/dev/f?birds=2&bird=1");
    ASSERT_EQ(r.gloves.size(), 1u);
    ASSERT_EQ(r.gloves_1.size(), 2u);
    EXPECT_EQ(r.glove(2, 1)->channels[1], 30.0 + 1.0 / 3.0);
    EXPECT_EQ(r.glove(1, 0)->channels[0], 10.0);
    EXPECT_EQ(r.glove(2, 0), nullptr) << "hand 0 has no sample 2";
    EXPECT_EQ(r.tracker(5, 1)->position[0], -0.4);
    ASSERT_EQ(r.steps.size(), 2u);
    EXPECT_EQ(r.steps[0].type, RecordType::HandGeometry);
    int hand = 0;
    std::string_view rest;
    ASSERT_TRUE(decodeOfHand(r.steps[0].payload, hand, rest));
    EXPECT_EQ(hand, 1);
    EXPECT_EQ(rest, "hand 1 bytes");
    const TickRecord& t = r.steps[1].tick;
    EXPECT_EQ(t.hands, 2);
    EXPECT_EQ(t.glove_seq, 1u);
    EXPECT_EQ(t.glove_seq_1, 2u);
    EXPECT_EQ(t.tracker_seq_1, 5u);
}

// A record of a second hand in a one-hand file, or a tick of another hand count, is not one
// of ours: refused naming the file, not played as something else.
TEST(InputRecordingHands, HandRecordsOutsideATwoHandRecordingAreRefused) {
    const std::string one = ::testing::TempDir() + "one_hand_with_hand1.rec";
    {
        InputRecordingWriter w(one, header(false));
        w.write(RecordType::HandGlove, encodeOfHand(1, encodeGlove(glove(1, 20.0))));
        ASSERT_TRUE(w.flush());
    }
    EXPECT_THROW(loadInputRecording(one), std::runtime_error);
    const std::string ticks = ::testing::TempDir() + "two_hands_one_hand_tick.rec";
    {
        InputRecordingWriter w(ticks, header(true));
        w.write(RecordType::Tick, encodeTick(TickRecord{1, 0.0, 1, 0, 0}));
        ASSERT_TRUE(w.flush());
    }
    try {
        loadInputRecording(ticks);
        FAIL() << "a one-hand tick in a two-hand recording was taken";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(ticks + ": malformed tick record"), std::string::npos)
            << e.what();
    }
    int hand = 0;
    std::string_view rest;
    EXPECT_FALSE(decodeOfHand(encodeOfHand(0, "x"), hand, rest)) << "hand 0 has its own types";
    EXPECT_FALSE(decodeOfHand(encodeOfHand(2, "x"), hand, rest));
}
