// The Flock link against hand-built bytes: start-up pauses, the ERC, F, O 36, group-mode birds.
// links: handd_drivers_flock
#include <chrono>
#include <deque>
#include <map>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "drivers/common/command_io.hpp"
#include "drivers/flock/flock_control.hpp"
#include "tests/unit/harness/scripted_stream.hpp"

using namespace handd::drivers;
using namespace handd::drivers::flock;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

// A peer that keeps every write with its time and answers O n with a canned reply.
class ScriptedFlock final : public handd::testing::ScriptedStream {
public:
    struct Write {
        Bytes bytes;
        Clock::time_point at;
    };
    std::map<std::uint8_t, Bytes> replies;
    std::vector<Write> writes;

    ScriptedFlock()
        : ScriptedStream(5ms) {}

    Bytes all() const {
        Bytes out;
        for (const Write& w : writes)
            out.insert(out.end(), w.bytes.begin(), w.bytes.end());
        return out;
    }
    // The time from the write holding `first` to the next write.
    std::chrono::milliseconds gapAfter(const Bytes& first) const {
        for (std::size_t i = 0; i + 1 < writes.size(); ++i)
            if (writes[i].bytes == first)
                return std::chrono::duration_cast<std::chrono::milliseconds>(writes[i + 1].at -
                                                                             writes[i].at);
        return std::chrono::milliseconds{-1};
    }
    // The time from the write before the one holding `bytes` to it.
    std::chrono::milliseconds gapBefore(const Bytes& bytes) const {
        for (std::size_t i = 1; i < writes.size(); ++i)
            if (writes[i].bytes == bytes)
                return std::chrono::duration_cast<std::chrono::milliseconds>(writes[i].at -
                                                                             writes[i - 1].at);
        return std::chrono::milliseconds{-1};
    }

private:
    void onWrite(const Bytes& b) override {
        writes.push_back({b, Clock::now()});
        if (b.size() == 2 && b[0] == 'O' && replies.count(b[1]))
            answer(replies[b[1]]);
    }
};

// O 36 of the manual's system status: one byte a unit, accessible 0x80, running 0x40,
// receiver 0x20, extended-range controller 0x10; 14 units in normal addressing.
Bytes status(std::initializer_list<std::uint8_t> units) {
    Bytes s(units);
    s.resize(14, 0);
    return s;
}

void answerStartUp(ScriptedFlock& peer, Bytes system_status) {
    peer.replies[36] = std::move(system_status);
    peer.replies[3] = {0x00, 0x00}; // position scaling 0: 36 in (144 with the ERT)
    peer.replies[10] = {0x00};      // no error
}

struct Link {
    DeviceHealth health;
    LinkContext ctx{health};
    TrackerEmitter emitter;
    std::vector<TrackerSample> samples;
    std::unique_ptr<DeviceLink> link;

    explicit Link(const LinkConfig& config) {
        emitter.setSink([this](const TrackerSample& s) { samples.push_back(s); });
        link = makeLink(config, emitter);
    }
};

LinkConfig noReset(LinkConfig c) {
    c.rts_reset = false;
    return c;
}

} // namespace

// VRPN vrpn_Flock.C, vrpn_Tracker_Flock::reset(): with an ERC, P 50 counts it
// (cSensors + d_useERT) and the receivers are addressed 0xF0 + i + d_useERT; the manual
// (p. 59, quoted there) asks for at least 300 ms before and after P 50; IGSTK's
// FBBAutoConfig and OpenTracker's autoConfig pause 600 ms; IGSTK's Run() sends F.
TEST(FlockLink, TwoReceiversBehindAnErcAreAddressedFromTwoAfterTheManualsPauses) {
    LinkConfig config = noReset({});
    config.birds = 2;
    config.reported = {2};
    config.ert = true;
    config.format = Format::PositionQuaternion;
    ScriptedFlock peer;
    answerStartUp(peer, status({0x80 | 0x40 | 0x10, 0x80 | 0x40 | 0x20, 0x80 | 0x40 | 0x20}));
    Link l(config);
    l.link->begin(peer, l.ctx);
    const Bytes expected{
        'B',                   // point mode
        'P',  50,  3,          // auto-configure three units: the ERC and two receivers
        'P',  35,  1,          // group mode
        0xF2, ']',             // receiver 1 is FBB address 2: POSITION/QUATERNION
        0xF2, 'L', 0x00, 0x00, // forward hemisphere
        0xF3, ']',             // receiver 2: address 3
        0xF3, 'L', 0x00, 0x00,
        'F',      // run
        'O',  36, // flock system status
        'O',  3,  // position scaling
        'O',  10, // error code
        '@',      // stream
    };
    EXPECT_EQ(peer.all(), expected);
    EXPECT_GE(peer.gapBefore({'P', 50, 3}), 600ms);
    EXPECT_GE(peer.gapAfter({'P', 50, 3}), 600ms);

    // Group-mode records end with the FBB address: receiver 2's are address 3's.
    const Bytes of_address_2{0x80, 0, 0, 0, 0, 0, 0x7F, 0x3F, 0, 0, 0, 0, 0, 0, 2};
    const Bytes of_address_3{0x80 | 0x10, 0, 0, 0, 0, 0, 0x7F, 0x3F, 0, 0, 0, 0, 0, 0, 3};
    l.link->consume(of_address_2, 1, l.ctx);
    l.link->consume(of_address_3, 2, l.ctx);
    ASSERT_EQ(l.samples.size(), 1u);
    EXPECT_NEAR(l.samples[0].position[0], 64 * 144.0 / 32768 * 0.0254, 1e-12); // 144 in
}

// One receiver behind an ERC is an FBB of two units, never a standalone bird.
TEST(FlockLink, OneReceiverBehindAnErcIsAnFbbOfTwoUnits) {
    LinkConfig config = noReset({});
    config.birds = 1;
    config.ert = true;
    config.format = Format::PositionAngles;
    config.autoconfig_wait = 300ms; // the manual's least pause
    ScriptedFlock peer;
    answerStartUp(peer, status({0x80 | 0x40 | 0x10, 0x80 | 0x40 | 0x20}));
    Link l(config);
    l.link->begin(peer, l.ctx);
    const Bytes expected{'B',  'P',  50,  2,   'P', 35,  1, 0xF2, 'Y', 0xF2, 'L',
                         0x00, 0x00, 'F', 'O', 36,  'O', 3, 'O',  10,  '@'};
    EXPECT_EQ(peer.all(), expected);
    EXPECT_GE(peer.gapBefore({'P', 50, 2}), 300ms);
}

// A standalone bird: no P 50, no addresses, but F before the stream; B and G on stop
// (VRPN's destructor sends B G; OpenTracker's close sleeps the bird with G).
TEST(FlockLink, AStandaloneBirdIsRunBeforeItStreamsAndPutToSleepOnStop) {
    ScriptedFlock peer;
    answerStartUp(peer, {});
    Link l(noReset({}));
    l.link->begin(peer, l.ctx);
    const Bytes expected{'B', ']', 'L', 0x00, 0x00, 'F', 'O', 3, 'O', 10, '@'};
    EXPECT_EQ(peer.all(), expected);
    peer.writes.clear();
    l.link->end(peer);
    EXPECT_EQ(peer.all(), (Bytes{'B', 'G'}));
}

// VRPN's reset() fails a flock whose O 36 lacks the running bit 0x40 on any unit.
TEST(FlockLink, AUnitNotRunningAfterFIsAConfigurationError) {
    LinkConfig config = noReset({});
    config.birds = 2;
    config.autoconfig_wait = 300ms;
    ScriptedFlock peer;
    answerStartUp(peer, status({0x80 | 0x40 | 0x20, 0x80 | 0x20}));
    Link l(config);
    try {
        l.link->begin(peer, l.ctx);
        FAIL() << "a flock with a sleeping unit was accepted";
    } catch (const DeviceError& e) {
        EXPECT_EQ(e.kind(), "configuration");
        const std::string what = e.what();
        EXPECT_NE(what.find("bird 2 (FBB address 2) is not running after F"), std::string::npos)
            << what;
        EXPECT_NE(what.find("e0 a0"), std::string::npos) << what;
    }
}

// Several birds on one FBB through one link: group mode (P 35 1) makes the flock send every
// bird's record with its FBB address as one more byte (the manual; VRPN's decoder takes the
// sensor from buffer[RECORD_SIZE-1] less one and less the ERC). The records below are
// written out byte by byte: x = 400 and 800 (words), the identity quaternion 32764, 0, 0, 0.
TEST(FlockLink, GroupModeRecordsOfEveryReportedBirdAreTaggedWithTheirReceiver) {
    LinkConfig config = noReset({});
    config.birds = 3;
    config.reported = {1, 3};
    config.autoconfig_wait = 300ms;
    ScriptedFlock peer;
    answerStartUp(peer, status({0xE0, 0xE0, 0xE0}));
    Link l(config);
    l.link->begin(peer, l.ctx);
    // Every receiver is configured; the reported ones must have a receiver (O 36).
    const Bytes expected{'B', 'P', 50,   3,   'P',  35,  1,   0xF1, ']',  0xF1, 'L',
                         0,   0,   0xF2, ']', 0xF2, 'L', 0,   0,    0xF3, ']',  0xF3,
                         'L', 0,   0,    'F', 'O',  36,  'O', 3,    'O',  10,   '@'};
    EXPECT_EQ(peer.all(), expected);

    const Bytes bird1{0x80 | 0x64, 0x00, 0, 0, 0, 0, 0x7F, 0x3F, 0, 0, 0, 0, 0, 0, 1};
    const Bytes bird2{0x80 | 0x48, 0x01, 0, 0, 0, 0, 0x7F, 0x3F, 0, 0, 0, 0, 0, 0, 2};
    const Bytes bird3{0x80 | 0x48, 0x01, 0, 0, 0, 0, 0x7F, 0x3F, 0, 0, 0, 0, 0, 0, 3};
    Bytes stream;
    for (const Bytes* r : {&bird1, &bird2, &bird3, &bird1})
        stream.insert(stream.end(), r->begin(), r->end());
    l.link->consume(stream, 7, l.ctx);
    const double step = 36.0 / 32768 * 0.0254; // one word unit at 36 in full scale
    ASSERT_EQ(l.samples.size(), 3u) << "bird 2 is not reported";
    EXPECT_EQ(l.samples[0].sensor, 1);
    EXPECT_NEAR(l.samples[0].position[0], 400 * step, 1e-12);
    EXPECT_EQ(l.samples[1].sensor, 3);
    EXPECT_NEAR(l.samples[1].position[0], 800 * step, 1e-12);
    EXPECT_EQ(l.samples[2].sensor, 1);
    for (const TrackerSample& s : l.samples)
        EXPECT_EQ(s.device_time_ns, 7);
}

// Behind an ERC, FBB address a is receiver a-1: address 2's record is bird 1's.
TEST(FlockLink, BehindAnErcTheAddressLessOneIsTheReceiver) {
    LinkConfig config = noReset({});
    config.birds = 2;
    config.ert = true;
    config.reported = {1, 2};
    config.autoconfig_wait = 300ms;
    ScriptedFlock peer;
    answerStartUp(peer, status({0xD0, 0xE0, 0xE0}));
    Link l(config);
    l.link->begin(peer, l.ctx);
    const Bytes of_address_3{0x80 | 0x10, 0, 0, 0, 0, 0, 0x7F, 0x3F, 0, 0, 0, 0, 0, 0, 3};
    const Bytes of_address_2{0x80, 0, 0, 0, 0, 0, 0x7F, 0x3F, 0, 0, 0, 0, 0, 0, 2};
    l.link->consume(of_address_3, 1, l.ctx);
    l.link->consume(of_address_2, 2, l.ctx);
    ASSERT_EQ(l.samples.size(), 2u);
    EXPECT_EQ(l.samples[0].sensor, 2);
    EXPECT_NEAR(l.samples[0].position[0], 64 * 144.0 / 32768 * 0.0254, 1e-12);
    EXPECT_EQ(l.samples[1].sensor, 1);
    EXPECT_NEAR(l.samples[1].position[0], 0.0, 1e-12);
}

// Every reported bird needs a receiver: the one without fails the start-up by name.
TEST(FlockLink, AReportedBirdWithoutAReceiverIsAConfigurationError) {
    LinkConfig config = noReset({});
    config.birds = 2;
    config.reported = {1, 2};
    config.autoconfig_wait = 300ms;
    ScriptedFlock peer;
    answerStartUp(peer, status({0xE0, 0xC0}));
    Link l(config);
    try {
        l.link->begin(peer, l.ctx);
        FAIL() << "bird 2 without a receiver was accepted";
    } catch (const DeviceError& e) {
        EXPECT_NE(std::string(e.what()).find("bird 2 (FBB address 2) has no receiver"),
                  std::string::npos)
            << e.what();
    }
}

namespace {

// The start-up's failure, or "" when it went through.
std::string startUpFailure(ScriptedFlock& peer) {
    Link l(noReset({}));
    try {
        l.link->begin(peer, l.ctx);
    } catch (const DeviceError& e) {
        EXPECT_EQ(e.kind(), "bad reply") << e.what();
        EXPECT_EQ(l.health.counters().errors, 0u) << "reported as a device error too";
        return e.what();
    }
    return "";
}

} // namespace

// docs/devices.md: O 3 is two bytes, least significant first, 1 for 72 in full scale (else
// 36 in: 0); O 10 is one byte, 0 or a code of the table's 1..35. Bytes that are neither are
// no reply of the flock's: a CyberGlove answering the flock's 'L' with its set reply "L 00"
// (the audit: "Flock error code 76"), a stream record still coming (codes 115, 116). The
// start-up fails as a reply error that names the bytes, not as a device error code.
TEST(FlockLink, AnO3ReplyThatIsNoScalingFailsTheStartUpNamingTheBytes) {
    for (const Bytes& reply :
         {Bytes{'L', 0x00}, Bytes{0x02, 0x00}, Bytes{0x00, 0x01}, Bytes{0x73, 0x74}}) {
        ScriptedFlock peer;
        answerStartUp(peer, {});
        peer.replies[3] = reply;
        const std::string what = startUpFailure(peer);
        EXPECT_EQ(what, "reply to O 3 is " + hexBytes(reply) +
                            " (position scaling 0 or 1 expected: 00 00 or 01 00)");
    }
}

TEST(FlockLink, AnO10ReplyOutsideTheErrorTableFailsTheStartUpNamingTheByte) {
    for (std::uint8_t byte : {std::uint8_t{36}, std::uint8_t{76}, std::uint8_t{115},
                              std::uint8_t{116}, std::uint8_t{0x80}, std::uint8_t{0xFF}}) {
        ScriptedFlock peer;
        answerStartUp(peer, {});
        peer.replies[10] = {byte};
        EXPECT_EQ(startUpFailure(peer),
                  "reply to O 10 is " + hexBytes(Bytes{byte}) + " (an error code 0..35 expected)");
    }
}

// A code of the table is the flock's own: counted and reported, and the start-up goes on
// (drivers.md); scaling 1 is 72 in.
TEST(FlockLink, ARealErrorCodeIsReportedAndTheStartUpGoesOn) {
    for (std::uint8_t code : {std::uint8_t{1}, std::uint8_t{30}, std::uint8_t{35}}) {
        ScriptedFlock peer;
        answerStartUp(peer, {});
        peer.replies[3] = {0x01, 0x00};
        peer.replies[10] = {code};
        Link l(noReset({}));
        l.link->begin(peer, l.ctx);
        EXPECT_EQ(peer.all().back(), '@');
        EXPECT_EQ(l.health.counters().errors, 1u);
        EXPECT_EQ(l.health.lastError(),
                  "Flock error code " + std::to_string(code) + " (O 10) at start-up");
        // POSITION/QUATERNION, x = 64 (word), the identity quaternion: 72 in full scale.
        const Bytes record{0x80 | 0x10, 0, 0, 0, 0, 0, 0x7F, 0x3F, 0, 0, 0, 0, 0, 0};
        l.link->consume(record, 1, l.ctx);
        ASSERT_EQ(l.samples.size(), 1u);
        EXPECT_NEAR(l.samples[0].position[0], 64 * 72.0 / 32768 * 0.0254, 1e-12);
    }
}
