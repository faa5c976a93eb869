// The 5DT decoders on tests/data's captures give their pinned output in any chunking.
// links: handd_drivers_fivedt handd_fake_core
#include <filesystem>
#include <string>

#include "drivers/fivedt/dg16_decoder.hpp"
#include "drivers/fivedt/dg5_decoder.hpp"
#include "tests/unit/harness/capture_check.hpp"

using namespace handd;
using namespace handd::drivers::fivedt;

namespace {

// A packet is decoded once the next packet's header follows it: the capture's last one is
// confirmed by the two header bytes the glove would send next.
std::vector<std::string> decodeGlove16(const fake::Capture& c, std::size_t chunk) {
    Dg16Decoder d;
    std::vector<std::string> lines;
    std::vector<std::uint8_t> bytes = c.bytes;
    bytes.insert(bytes.end(), {'<', 'D'});
    handd::testing::feedChunks(d, bytes, chunk, [&](const Dg16Event& e) {
        if (e.kind == Dg16Event::Kind::Info) {
            lines.push_back(e.right ? "hand right" : "hand left");
            return;
        }
        std::string line = "glove";
        for (std::size_t i = 0; i < 14; ++i)
            line += " " + std::to_string(e.values[i]);
        lines.push_back(line);
    });
    lines.push_back("resyncs " + std::to_string(d.resyncs()));
    return lines;
}

std::vector<std::string> decodeGlove5(const fake::Capture& c, std::size_t chunk) {
    Dg5Decoder d;
    std::vector<std::string> lines;
    handd::testing::feedChunks(d, c.bytes, chunk, [&](const Dg5Record& r) {
        std::string line = "glove";
        for (auto f : r.fingers)
            line += " " + std::to_string(f);
        lines.push_back(line);
    });
    lines.push_back("resyncs " + std::to_string(d.resyncs()));
    return lines;
}

} // namespace

TEST(FiveDtCaptures, DecodeToTheExpectedOutput) {
    // The Data Glove 16 captures are checked below: their decoder drops a packet that
    // garbage follows, which the emulator's expected file keeps.
    handd::testing::checkCaptures("5dt", 2, decodeGlove5, [](const fake::Capture& c) {
        return fake::configWords(c.header.at("config")).at("model") != "16";
    });
}

// A Data Glove 16 packet counts only when the next packet's header follows it
// (drivers.md): the packet just before a garbage burst is dropped with the burst. So the
// decoder's lines are the expected file's, less at most one glove line a burst, with the
// same resync count (one a burst).
TEST(FiveDtCaptures, Glove16CapturesDecodeToTheExpectedOutputLessThePacketsGarbageFollows) {
    std::size_t captures = 0;
    for (const auto& path : handd::testing::capturesOf("5dt")) {
        fake::Capture c;
        std::vector<std::string> want;
        ASSERT_NO_FATAL_FAILURE(handd::testing::readCaptureCase(path, c, want));
        if (fake::configWords(c.header.at("config")).at("model") != "16")
            continue;
        ++captures;
        ASSERT_NE(want.back(), "resyncs 0") << path;
        const std::size_t bursts = std::stoul(want.back().substr(std::string("resyncs ").size()));
        for (std::size_t chunk :
             {std::size_t{1}, std::size_t{7}, std::size_t{64}, c.bytes.size()}) {
            const auto got = decodeGlove16(c, chunk);
            const std::string where =
                path.filename().string() + " in reads of " + std::to_string(chunk);
            ASSERT_EQ(got.back(), want.back()) << where;
            ASSERT_LE(got.size(), want.size()) << where;
            ASSERT_GE(got.size() + bursts, want.size()) << where;
            // got is want with some glove lines left out, in order.
            std::size_t w = 0;
            for (std::size_t g = 0; g + 1 < got.size(); ++g, ++w) {
                while (w + 1 < want.size() && got[g] != want[w] && want[w].rfind("glove ", 0) == 0)
                    ++w;
                ASSERT_LT(w + 1, want.size()) << where << ": line " << g + 1 << " " << got[g];
                EXPECT_EQ(got[g], want[w]) << where << ", line " << g + 1;
            }
        }
    }
    EXPECT_GE(captures, 1u);
}
