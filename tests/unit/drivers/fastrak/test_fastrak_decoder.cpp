// Fastrak framing on hand-made records: binary floats, ASCII fields, stations, resync, routing.
// links: handd_drivers_fastrak
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "drivers/fastrak/fastrak_control.hpp"
#include "drivers/fastrak/fastrak_decoder.hpp"
#include "drivers/fastrak/fastrak_protocol.hpp"

using namespace handd::drivers;
using namespace handd::drivers::fastrak;

namespace {

std::vector<Record> decodeAll(Decoder& d, const std::string& bytes) {
    std::vector<Record> out;
    feedDecoder(d, std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()),
                [&](const Record& r) { out.push_back(r); });
    return out;
}

std::string floats(std::initializer_list<float> values) {
    std::string out;
    for (float f : values) {
        char b[4];
        std::memcpy(b, &f, 4);
        out.append(b, 4);
    }
    return out;
}

} // namespace

TEST(FastrakDecoder, RecordSizesFollowTheOutputList) {
    EXPECT_EQ(recordBytes(std::vector<int>{2, 4, 1}, false), 47u); // the default list
    EXPECT_EQ(recordBytes(std::vector<int>{2, 11, 0}, true), 32u); // the facts' binary list
    EXPECT_EQ(recordBytes(std::vector<int>{2, 11, 1}, false), 54u);
}

TEST(FastrakDecoder, BinaryRecordsAreInchesAndAWXYZQuaternion) {
    Decoder d({true, outputItems(true), false});
    const std::string rec = "02 " + floats({10.0f, -5.0f, 2.5f, 0.5f, 0.5f, -0.5f, 0.5f}) + " ";
    ASSERT_EQ(rec.size(), 32u);
    const auto r = decodeAll(d, rec);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].station, 2);
    EXPECT_NEAR(r[0].position_m[0], 0.254, 1e-7);
    EXPECT_NEAR(r[0].position_m[1], -0.127, 1e-7);
    EXPECT_NEAR(r[0].orientation[2], -0.5, 1e-7);
}

TEST(FastrakDecoder, AsciiFieldsAreSevenCharactersWithoutSeparators) {
    Decoder d({false, {2, 4, 1}, false});
    // Negative values fill the field: no space between "-123.45" and the next one.
    const std::string rec = "01 " + std::string("  12.34-123.45   0.00") +
                            std::string("  90.00   0.00   0.00") + "\r\n";
    ASSERT_EQ(rec.size(), 47u);
    const auto r = decodeAll(d, rec);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_NEAR(r[0].position_m[0], 12.34 * 0.0254, 1e-9);
    EXPECT_NEAR(r[0].position_m[1], -123.45 * 0.0254, 1e-9);
    EXPECT_NEAR(r[0].orientation[0], std::sqrt(0.5), 1e-9); // azimuth 90: about z
    EXPECT_NEAR(r[0].orientation[3], std::sqrt(0.5), 1e-9);
}

TEST(FastrakDecoder, AWeakSignalLetterIsKeptAndGarbageResyncs) {
    Decoder d({true, outputItems(true), false});
    const std::string good = "01E" + floats({1, 2, 3, 1, 0, 0, 0}) + " ";
    const std::string garbage = "0\x35xx01\x01" + std::string("\0\0\x80\x7f", 4); // fake headers
    const auto r = decodeAll(d, good + garbage + good);
    ASSERT_EQ(r.size(), 2u);
    EXPECT_EQ(r[0].status, 'E');
    EXPECT_EQ(d.resyncs(), 1u);
}

TEST(FastrakDecoder, ImplausibleValuesAreNotRecords) {
    Decoder d({true, outputItems(true), false});
    const std::string far = "01 " + floats({5000, 0, 0, 1, 0, 0, 0}) + " ";
    const std::string zero_q = "01 " + floats({1, 2, 3, 0, 0, 0, 0}) + " ";
    const std::string nan = "01 " + floats({NAN, 2, 3, 1, 0, 0, 0}) + " ";
    EXPECT_TRUE(decodeAll(d, far + zero_q + nan).empty());
}

TEST(FastrakDecoder, AnItemItCannotDecodeIsRefusedAtConstruction) {
    EXPECT_THROW(Decoder({true, {2, 5}, false}), std::invalid_argument);
}

// With several stations active the Fastrak sends each station's record in turn, each with
// its station digit after the '0' (the manual; VRPN's decoder takes the sensor from
// buffer[1] - '1'). One link reports stations 1 and 3 from one stream, each sample tagged
// with its station; station 2's records are framed and dropped.
TEST(FastrakLink, RecordsOfEveryReportedStationAreTaggedWithTheirStation) {
    DeviceHealth health;
    LinkContext ctx(health);
    TrackerEmitter emitter;
    std::vector<TrackerSample> samples;
    emitter.setSink([&](const TrackerSample& s) { samples.push_back(s); });
    LinkConfig config;
    config.stations = {1, 3};
    const auto link = makeLink(config, emitter);
    const std::string q = floats({1.0f, 0.0f, 0.0f, 0.0f});
    const std::string stream = "01 " + floats({1.0f, 2.0f, 3.0f}) + q + " " + //
                               "02 " + floats({4.0f, 5.0f, 6.0f}) + q + " " + //
                               "03D" + floats({7.0f, 8.0f, 9.0f}) + q + " " + //
                               "01 " + floats({1.5f, 2.0f, 3.0f}) + q + " ";
    ASSERT_EQ(stream.size(), 4 * 32u);
    link->consume(std::span(reinterpret_cast<const std::uint8_t*>(stream.data()), stream.size()), 5,
                  ctx);
    ASSERT_EQ(samples.size(), 3u);
    EXPECT_EQ(samples[0].sensor, 1);
    EXPECT_NEAR(samples[0].position[0], 0.0254, 1e-7);
    EXPECT_EQ(samples[1].sensor, 3);
    EXPECT_NEAR(samples[1].position[0], 7 * 0.0254, 1e-6);
    EXPECT_EQ(samples[2].sensor, 1);
    EXPECT_NEAR(samples[2].position[0], 1.5 * 0.0254, 1e-7);
    EXPECT_EQ(samples[2].seq, 3u); // one device, one count
    // Station 3's weak-signal letter is its own: counted once, station 1's records are clean.
    EXPECT_EQ(health.counters().errors, 1u);
    EXPECT_NE(health.lastError().find("station 3"), std::string::npos) << health.lastError();
    EXPECT_EQ(health.counters().resyncs, 0u);
}
