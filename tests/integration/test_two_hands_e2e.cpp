// Two hands end to end: the real handd on a two-hand sim scenario (both hands from one spec,
// each hand's simulated glove and tracker at their rates), measured from its frames alone.
#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/integration/frame_analysis.hpp"

using namespace handd::testing;
using handd::v1::Frame;

namespace {

constexpr int kThumbTip = 2;
constexpr int kIndexTip = 5;
constexpr int kPalmCentre = 15; // the first palm sensor

std::vector<Frame> play(const std::string& name, const std::string& scenario, double seconds,
                        const std::string& extra = "") {
    const std::string dir = ::testing::TempDir();
    const std::string frames = dir + name + ".frames", log = dir + name + ".log";
    const std::string args = "--glove sim:" + scenario + " --tracker sim:" + scenario +
                             " --mode coupled --duration " + std::to_string(seconds) +
                             " --record-frames " + frames + " --listen unix:" + dir + name +
                             ".sock " + extra;
    const int status = runHandd(args, log);
    EXPECT_EQ(status, 0) << slurp(log);
    return status == 0 ? readFrames(frames) : std::vector<Frame>{};
}

V3 position(const Frame& f) {
    return of(f.objects(0).world_from_object().position());
}
const handd::v1::Pose& wrist(const Frame& f, int hand) {
    return f.hands(hand).measured().world_from_wrist();
}
bool secure(const Frame& f) {
    return f.objects(0).grasp() == handd::v1::GRASP_STATE_SECURE_GRASP;
}

// The sphere is passed from the right hand (0) to the left (1): from the first secure grasp
// until the left lets it go, one hand holds it securely on every frame, the holder changes
// once, and under each holder the sphere stays where it was in that holder's wrist frame.
TEST(TwoHandsE2e, HandOverPassesTheSphereWithoutADropAndKeepsItRigidInTheHoldersHand) {
    const std::vector<Frame> frames = play("e2e_handover", "hand-over", 7.9);
    ASSERT_GT(frames.size(), 5000u);
    ASSERT_EQ(frames.front().hands_size(), 2);
    EXPECT_EQ(frames.front().hands(0).side(), handd::v1::HAND_SIDE_RIGHT);
    EXPECT_EQ(frames.front().hands(1).side(), handd::v1::HAND_SIDE_LEFT);
    std::size_t first = 0;
    while (first < frames.size() && !secure(frames[first]))
        ++first;
    ASSERT_LT(first, frames.size()) << "the right hand grasped it";
    EXPECT_EQ(frames[first].objects(0).hand(), 0u);
    std::size_t last = first;
    while (last + 1 < frames.size() && secure(frames[last + 1]))
        ++last;
    int passes = 0;
    std::uint32_t holder = 0;
    V3 in_hand = inFrame(wrist(frames[first], 0), position(frames[first]));
    double worst = 0.0, carried = 0.0;
    for (std::size_t k = first; k <= last; ++k) {
        const std::uint32_t now = frames[k].objects(0).hand();
        if (now != holder) {
            ++passes;
            holder = now;
            in_hand = inFrame(wrist(frames[k], static_cast<int>(holder)), position(frames[k]));
        }
        const V3 here = inFrame(wrist(frames[k], static_cast<int>(holder)), position(frames[k]));
        worst = std::max(worst, norm(here - in_hand));
        carried = std::max(carried, norm(position(frames[k]) - position(frames[first])));
    }
    EXPECT_EQ(passes, 1) << "one hand-over";
    EXPECT_EQ(holder, 1u) << "the left hand holds it at the end";
    EXPECT_LE(worst, 0.001) << "rigid in the holder's wrist frame";
    EXPECT_GT(carried, 0.05) << "the hands carried it";
    ASSERT_LT(last + 1, frames.size()) << "the left hand let it go";
    // Let go, it rests.
    const V3 left_at = position(frames[last + 1]);
    for (std::size_t k = last + 1; k < frames.size(); ++k)
        ASSERT_LE(norm(position(frames[k]) - left_at), 1e-6);
}

// Two palms squeeze a box and lift it: never a secure grasp, the box rises at least 10 cm with
// the palms' midpoint (within 2 mm of where that midpoint carried it), and rests once they open.
TEST(TwoHandsE2e, BoxCarryMovesWithBothPalmsAndRestsWhenTheyOpen) {
    const std::vector<Frame> frames = play("e2e_boxcarry", "box-carry", 8.9);
    ASSERT_GT(frames.size(), 5000u);
    const auto palms = [](const Frame& f) {
        return touching(f.hands(0).sensors(kPalmCentre)) &&
               touching(f.hands(1).sensors(kPalmCentre));
    };
    const auto midpoint = [](const Frame& f) {
        return 0.5 * (of(f.hands(0).sensors(kPalmCentre).measured_centre()) +
                      of(f.hands(1).sensors(kPalmCentre).measured_centre()));
    };
    std::size_t begin = 0;
    while (begin < frames.size() && !palms(frames[begin]))
        ++begin;
    ASSERT_LT(begin, frames.size()) << "both palms touched the box";
    std::size_t end = begin;
    while (end + 1 < frames.size() && palms(frames[end + 1]))
        ++end;
    const V3 box0 = position(frames[begin]), mid0 = midpoint(frames[begin]);
    double worst = 0.0, lift = 0.0;
    for (std::size_t k = begin; k <= end; ++k) {
        EXPECT_FALSE(secure(frames[k])) << "no secure grasp: the palms carry it";
        const V3 box = position(frames[k]) - box0;
        worst = std::max(worst, norm(box - (midpoint(frames[k]) - mid0)));
        lift = std::max(lift, box.z);
    }
    EXPECT_GE(lift, 0.10);
    EXPECT_LE(worst, 0.002);
    // Opened, no palm touches it and it stays where they left it.
    std::size_t free = end + 1;
    while (free < frames.size() && (touching(frames[free].hands(0).sensors(kPalmCentre)) ||
                                    touching(frames[free].hands(1).sensors(kPalmCentre))))
        ++free;
    ASSERT_LT(free + 100, frames.size()) << "the palms opened before the end";
    const V3 rest = position(frames[free]);
    for (std::size_t k = free; k < frames.size(); ++k)
        ASSERT_LE(norm(position(frames[k]) - rest), 1e-6);
}

// The mean turn of the sphere over the right hand's (hand 0's, the frame's top level) grips
// of at least half a second, and how many there were.
struct Rolls {
    double mean = 0.0;
    std::size_t count = 0;
};
Rolls rollsOf(const std::vector<Frame>& frames) {
    Rolls r;
    for (const Window& w : grips(frames, kIndexTip, kThumbTip, 500)) {
        r.mean += norm(turned(frames[w.begin].objects(0).world_from_object().orientation(),
                              frames[w.end - 1].objects(0).world_from_object().orientation()));
        ++r.count;
    }
    if (r.count > 0)
        r.mean /= static_cast<double>(r.count);
    return r;
}

// The left hand's pinch holds the sphere securely while the right hand plays roll-sphere's
// rolls on it: each roll turns it as roll-sphere's rolls turn theirs (both with torsor =
// "sum": under the mean, the holder's still tips count in it and halve the turn, docs/model.md
// "Two hands"), and the holding tips stay on it throughout.
TEST(TwoHandsE2e, RollHeldTurnsTheSphereAsTheOneHandRollWhileThePinchHolds) {
    const std::string config = ::testing::TempDir() + "e2e_sum.toml";
    std::ofstream(config) << "[model]\ntorsor = \"sum\"\n";
    const std::vector<Frame> held = play("e2e_rollheld", "roll-held", 10.4, "--config " + config);
    const std::vector<Frame> alone =
        play("e2e_rollalone", "roll-sphere", 9.4, "--config " + config);
    ASSERT_GT(held.size(), 5000u);
    ASSERT_GT(alone.size(), 5000u);
    std::size_t first = 0;
    while (first < held.size() && !secure(held[first]))
        ++first;
    ASSERT_LT(first, held.size());
    std::size_t lost = first;
    for (std::size_t k = first; k < held.size(); ++k) {
        const Frame& f = held[k];
        if (!secure(f) || f.objects(0).hand() != 1u || !touching(f.hands(1).sensors(kThumbTip)) ||
            !touching(f.hands(1).sensors(kIndexTip)))
            break;
        lost = k;
    }
    EXPECT_GT(held[lost].time_s() - held[first].time_s(), 8.0)
        << "the left hand held it, both tips on it, through the rolls";
    const Rolls two = rollsOf(held), one = rollsOf(alone);
    ASSERT_GE(two.count, 2u);
    ASSERT_GE(one.count, 2u);
    EXPECT_GT(one.mean, 0.2) << "roll-sphere's rolls turned its sphere";
    EXPECT_NEAR(two.mean, one.mean, 0.15 * one.mean)
        << two.count << " and " << one.count << " rolls";
}

} // namespace
