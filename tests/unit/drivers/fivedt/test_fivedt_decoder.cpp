// 5DT framing on hand-made bytes: Glove 5 length and checksum learning, Glove 16 packets.
// links: handd_drivers_fivedt
#include <algorithm>
#include <array>
#include <cstdint>

#include <gtest/gtest.h>

#include "drivers/fivedt/dg16_decoder.hpp"
#include "drivers/fivedt/dg5_decoder.hpp"

using namespace handd::drivers;
using namespace handd::drivers::fivedt;

namespace {

std::vector<std::uint8_t> dg5(std::uint8_t base, bool tenth, bool good_sum = true) {
    std::vector<std::uint8_t> r{0x80};
    for (std::uint8_t i = 0; i < 7; ++i)
        r.push_back(static_cast<std::uint8_t>(base + i));
    unsigned sum = 0;
    for (std::size_t i = 1; i < 8; ++i)
        sum += r[i];
    r.push_back(static_cast<std::uint8_t>(good_sum ? sum : sum + 1));
    if (tenth)
        r.push_back(0x55);
    return r;
}

template <class D, class E> std::vector<E> decodeAll(D& d, const std::vector<std::uint8_t>& bytes) {
    std::vector<E> out;
    feedDecoder(d, bytes, [&](const E& e) { out.push_back(e); });
    return out;
}

std::vector<std::uint8_t> stream(int n, bool tenth, std::uint8_t step = 1) {
    std::vector<std::uint8_t> out;
    for (int k = 0; k < n; ++k) {
        const auto r = dg5(static_cast<std::uint8_t>(10 + k * step), tenth);
        out.insert(out.end(), r.begin(), r.end());
    }
    return out;
}

} // namespace

TEST(Dg5Decoder, LearnsNineAndTenByteRecordsFromTheHeaders) {
    for (bool tenth : {false, true}) {
        Dg5Decoder d;
        const auto r = decodeAll<Dg5Decoder, Dg5Record>(d, stream(12, tenth));
        // The last record of a learning decoder waits for the next header: 11 of 12.
        ASSERT_GE(r.size(), 11u);
        EXPECT_EQ(d.recordLength(), tenth ? 10u : 9u);
        EXPECT_EQ(r[0].fingers[0], 10);
        EXPECT_EQ(r[1].fingers[0], 11);
        EXPECT_EQ(r[0].pitch, 15);
        EXPECT_EQ(r[0].tail.has_value(), tenth);
        EXPECT_EQ(d.resyncs(), 0u);
    }
}

TEST(Dg5Decoder, DataBytesEqualToTheHeaderDoNotShiftTheFrame) {
    Dg5Decoder d;
    std::vector<std::uint8_t> bytes = stream(10, false);
    auto tricky = dg5(0x7E, false); // fingers 0x7E, 0x7F, 0x80, ...
    bytes.insert(bytes.end(), tricky.begin(), tricky.end());
    const auto tail = stream(3, false);
    bytes.insert(bytes.end(), tail.begin(), tail.end());
    const auto r = decodeAll<Dg5Decoder, Dg5Record>(d, bytes);
    ASSERT_EQ(r.size(), 14u);
    EXPECT_EQ(r[10].fingers[2], 0x80);
    EXPECT_EQ(d.resyncs(), 0u);
}

TEST(Dg5Decoder, ALearntChecksumDropsACorruptRecord) {
    Dg5Decoder d;
    auto bytes = stream(10, false);
    const auto bad = dg5(50, false, false);
    bytes.insert(bytes.end(), bad.begin(), bad.end());
    const auto tail = stream(3, false, 0);
    bytes.insert(bytes.end(), tail.begin(), tail.end());
    const auto r = decodeAll<Dg5Decoder, Dg5Record>(d, bytes);
    EXPECT_EQ(d.checksum(), Dg5Checksum::DataSum);
    for (const auto& rec : r)
        EXPECT_NE(rec.fingers[0], 50);
    EXPECT_EQ(d.resyncs(), 1u);
}

TEST(Dg5Decoder, ChecksumsThatFollowNoRuleAreNotEnforced) {
    Dg5Decoder d;
    std::vector<std::uint8_t> bytes;
    for (int k = 0; k < 12; ++k) {
        const auto r = dg5(static_cast<std::uint8_t>(k), false, k % 2 == 0);
        bytes.insert(bytes.end(), r.begin(), r.end());
    }
    const auto r = decodeAll<Dg5Decoder, Dg5Record>(d, bytes);
    EXPECT_EQ(d.checksum(), Dg5Checksum::Unchecked);
    EXPECT_EQ(r.size(), 12u);
}

TEST(Dg16Decoder, DataAndInfoPacketsAfterGarbage) {
    Dg16Decoder d;
    std::vector<std::uint8_t> bytes{0x11, '<', 'x', 0x22};           // garbage: one resync
    const std::vector<std::uint8_t> info{'<', 'I', 1, 2, 1, 1, '>'}; // a right glove, wired
    bytes.insert(bytes.end(), info.begin(), info.end());
    for (int k = 0; k < 3; ++k) {
        bytes.insert(bytes.end(), {'<', 'D'});
        for (int i = 0; i < 16; ++i) {
            const int v = 4095 - i - k;
            bytes.insert(bytes.end(),
                         {static_cast<std::uint8_t>(v >> 8), static_cast<std::uint8_t>(v)});
        }
        bytes.insert(bytes.end(), {0x00, '>'});
    }
    auto e = decodeAll<Dg16Decoder, Dg16Event>(d, bytes);
    // The last packet waits for the next one's header to confirm where it ends.
    ASSERT_EQ(e.size(), 3u);
    EXPECT_EQ(e[0].kind, Dg16Event::Kind::Info);
    EXPECT_TRUE(e[0].right);
    EXPECT_EQ(e[1].values[0], 4095);
    EXPECT_EQ(d.resyncs(), 1u);
    e = decodeAll<Dg16Decoder, Dg16Event>(d, {'<', 'D'});
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0].values[15], 4095 - 15 - 2);
    EXPECT_EQ(d.resyncs(), 1u);
}

namespace {

// A data packet as docs/devices.md gives it: '<', 'D', 16 big-endian 16-bit values, two
// trailing bytes (not in the facts: 0x00 and '>' here).
std::vector<std::uint8_t> dg16Data(const std::array<std::uint16_t, kDg16Sensors>& values) {
    std::vector<std::uint8_t> p{'<', 'D'};
    for (std::uint16_t v : values)
        p.insert(p.end(), {static_cast<std::uint8_t>(v >> 8), static_cast<std::uint8_t>(v)});
    p.insert(p.end(), {0x00, '>'});
    return p;
}

std::array<std::uint16_t, kDg16Sensors> allOf(std::uint16_t v) {
    std::array<std::uint16_t, kDg16Sensors> a{};
    a.fill(v);
    return a;
}

void append(std::vector<std::uint8_t>& out, const std::vector<std::uint8_t>& bytes,
            std::size_t n = SIZE_MAX) {
    out.insert(out.end(), bytes.begin(), bytes.begin() + std::min(n, bytes.size()));
}

} // namespace

// The audit's case: in sync, one packet cut after 20 of its 36 bytes, then whole packets.
// The 36 bytes from the cut packet's '<' hold the next packet's "<D" as word 9 (0x3C44): no
// reading may come of them, and the loss is one resync.
TEST(Dg16Decoder, APacketCutShortInSyncIsDroppedNotDecoded) {
    for (std::size_t cut : {2u, 3u, 11u, 20u, 21u, 33u, 34u, 35u}) {
        Dg16Decoder d;
        const auto good = dg16Data(allOf(1000));
        std::vector<std::uint8_t> bytes;
        for (int k = 0; k < 5; ++k)
            append(bytes, good);
        append(bytes, dg16Data(allOf(2000)), cut);
        for (int k = 0; k < 5; ++k)
            append(bytes, good);
        append(bytes, good, 2); // the next header confirms the last whole packet
        const auto e = decodeAll<Dg16Decoder, Dg16Event>(d, bytes);
        EXPECT_EQ(e.size(), 10u) << "cut after " << cut;
        for (const auto& ev : e)
            for (std::uint16_t v : ev.values)
                ASSERT_EQ(v, 1000) << "cut after " << cut;
        EXPECT_EQ(d.resyncs(), 1u) << "cut after " << cut;
    }
}

// A '<' alone does not confirm an end: cut after 21 bytes, the byte where the packet would
// end is the low byte of the next packet's word 6, here 0x013C. Only the type letter that
// must follow the '<' tells the two apart.
TEST(Dg16Decoder, AValueByteEqualToTheHeaderDoesNotConfirmACutPacket) {
    Dg16Decoder d;
    auto tricky = allOf(1000);
    tricky[6] = 0x013C;
    std::vector<std::uint8_t> bytes;
    append(bytes, dg16Data(allOf(1000)));
    append(bytes, dg16Data(allOf(2000)), 21);
    append(bytes, dg16Data(tricky));
    append(bytes, dg16Data(allOf(1000)), 2);
    const auto e = decodeAll<Dg16Decoder, Dg16Event>(d, bytes);
    ASSERT_EQ(e.size(), 2u);
    EXPECT_EQ(e[0].values, allOf(1000));
    EXPECT_EQ(e[1].values, tricky);
    EXPECT_EQ(d.resyncs(), 1u);
}

// A byte lost inside a packet (an overrun) shifts the rest by one: the packet is dropped.
TEST(Dg16Decoder, APacketMissingAByteIsDropped) {
    Dg16Decoder d;
    auto short_one = dg16Data(allOf(2000));
    short_one.erase(short_one.begin() + 17);
    std::vector<std::uint8_t> bytes;
    append(bytes, dg16Data(allOf(1000)));
    append(bytes, short_one);
    append(bytes, dg16Data(allOf(1000)));
    append(bytes, dg16Data(allOf(1000)), 2);
    const auto e = decodeAll<Dg16Decoder, Dg16Event>(d, bytes);
    ASSERT_EQ(e.size(), 2u);
    for (const auto& ev : e)
        EXPECT_EQ(ev.values, allOf(1000));
    EXPECT_EQ(d.resyncs(), 1u);
}
