// LatestFrame alone: newest replaces, what counts as conflated, and its gates in order: the
// paced FrameRead and its window (the queue watch, on model links), max_rate_hz, the
// kernel's queue, the retry without a tick.
// links: handd_server handd_pacing
#include <algorithm>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "daemon/server/latest_frame.hpp"

using namespace handd;
using namespace handd::server;
using Verdict = LatestFrame::Verdict;

namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kStart = 9'000 * kMs;

std::shared_ptr<const v1::Frame> frame(std::uint64_t seq) {
    auto f = std::make_shared<v1::Frame>();
    f->set_seq(seq);
    f->set_tick_monotonic_ns(kStart + static_cast<std::int64_t>(seq) * kMs); // 1 kHz
    return f;
}

wire::SharedBytes bytes(std::size_t n) {
    return std::make_shared<const std::string>(n, 'b');
}

// A kernel queue the test sets, and how often the session would have asked it.
struct Kernel {
    bool busy = false;
    int asked = 0;
    auto check() {
        return [this] {
            ++asked;
            return busy;
        };
    }
};

} // namespace

TEST(LatestFrame, TheNewestReplacesAndOnlyADueFrameCountsAsConflated) {
    FrameBudget budget(1 << 20);
    FrameAccount account(budget);
    LatestFrame latest(account, 0, 1, false); // every tick due
    EXPECT_FALSE(latest.holding());
    EXPECT_FALSE(latest.replace(frame(1))) << "nothing waited";
    EXPECT_TRUE(latest.holding());
    EXPECT_FALSE(latest.encoded());
    EXPECT_EQ(latest.seq(), 1u);
    ASSERT_TRUE(latest.attach(bytes(100)));
    EXPECT_EQ(account.held(), 100u);
    EXPECT_TRUE(latest.replace(frame(2))) << "a due frame replaced";
    EXPECT_EQ(latest.seq(), 2u);
    EXPECT_EQ(account.held(), 0u) << "the replaced frame's charge went back";

    LatestFrame limited(account, 50, 1, false); // 20 ms
    Kernel kernel;
    limited.replace(frame(1));
    ASSERT_EQ(limited.gate(std::nullopt, kernel.check()), Verdict::Write);
    ASSERT_TRUE(limited.attach(bytes(10)));
    limited.take(true);
    account.release(10);
    limited.replace(frame(2)); // 1 ms later: not due
    EXPECT_FALSE(limited.replace(frame(3))) << "a frame not yet due is no conflation";
}

TEST(LatestFrame, AFrameGoesWhenDueAndTheKernelHoldsNothing) {
    FrameBudget budget(1 << 20);
    FrameAccount account(budget);
    LatestFrame latest(account, 0, 1, false);
    Kernel kernel;
    latest.replace(frame(1));
    kernel.busy = true;
    EXPECT_EQ(latest.gate(std::nullopt, kernel.check()), Verdict::Wait);
    EXPECT_EQ(kernel.asked, 1);
    EXPECT_TRUE(latest.replace(frame(2))) << "due, held by the kernel: conflated";
    kernel.busy = false;
    EXPECT_EQ(latest.gate(std::nullopt, kernel.check()), Verdict::Write);
    EXPECT_EQ(kernel.asked, 2);
    // Cleared: asked again (the encoded frame's write), it goes without another ioctl.
    ASSERT_TRUE(latest.attach(bytes(64)));
    EXPECT_EQ(latest.gate(std::nullopt, kernel.check()), Verdict::Write);
    EXPECT_EQ(kernel.asked, 2);
    const auto taken = latest.take(true);
    ASSERT_TRUE(taken);
    EXPECT_EQ(taken->size(), 64u);
    EXPECT_FALSE(latest.holding());
    EXPECT_EQ(account.held(), 64u) << "in flight: charged until written";
}

TEST(LatestFrame, MaxRateHoldsFramesUntilDueAndAsksNoKernelMeanwhile) {
    FrameBudget budget(1 << 20);
    FrameAccount account(budget);
    LatestFrame latest(account, 100, 1, false); // 10 ms: due again 8.75 ms + phase after
    Kernel kernel;
    latest.replace(frame(1));
    ASSERT_EQ(latest.gate(std::nullopt, kernel.check()), Verdict::Write);
    latest.attach(bytes(10));
    latest.take(true);
    int waited = 0;
    std::uint64_t seq = 2;
    for (;; ++seq) {
        latest.replace(frame(seq));
        if (latest.gate(std::nullopt, kernel.check()) == Verdict::Write)
            break;
        ++waited;
    }
    EXPECT_EQ(kernel.asked, 2) << "the kernel is asked only once a frame is due";
    EXPECT_GE(seq - 1, 9u) << "due 8.75 ms after the first at the soonest";
    EXPECT_LT(seq - 1, 20u) << "and within 18.75 ms";
    EXPECT_EQ(waited, static_cast<int>(seq - 2));
}

TEST(LatestFrame, APacedFrameWaitsForTheReadOfTheOneBefore) {
    FrameBudget budget(1 << 20);
    FrameAccount account(budget);
    LatestFrame latest(account, 0, 1, true);
    Kernel kernel;
    latest.replace(frame(1));
    ASSERT_EQ(latest.gate(std::nullopt, kernel.check()), Verdict::Write);
    latest.attach(bytes(10));
    latest.take(true);
    EXPECT_TRUE(latest.awaitingRead());
    EXPECT_FALSE(latest.frameRead(1)) << "nothing waits: nothing to look at";
    EXPECT_FALSE(latest.awaitingRead());
    latest.replace(frame(2));
    ASSERT_EQ(latest.gate(std::nullopt, kernel.check()), Verdict::Write);
    latest.attach(bytes(10));
    latest.take(true);
    latest.replace(frame(3));
    const int asked = kernel.asked;
    EXPECT_EQ(latest.gate(std::nullopt, kernel.check()), Verdict::Hold);
    EXPECT_EQ(kernel.asked, asked) << "held for the read: the kernel is not asked";
    EXPECT_TRUE(latest.replace(frame(4))) << "due, held for the read: conflated";
    EXPECT_FALSE(latest.frameRead(1)) << "an older seq frees nothing";
    EXPECT_EQ(latest.gate(std::nullopt, kernel.check()), Verdict::Hold);
    EXPECT_TRUE(latest.frameRead(2)) << "read: the waiting frame is looked at again";
    EXPECT_EQ(latest.gate(std::nullopt, kernel.check()), Verdict::Write);
    // Unpaced, FrameRead changes nothing.
    LatestFrame unpaced(account, 0, 2, false);
    unpaced.replace(frame(5));
    EXPECT_FALSE(unpaced.frameRead(5));
}

// The paced window: one frame on a short round trip, 1 + rtt x rate on a long one, so a far
// link whose reads come back 100 ms after each write keeps its 60 Hz; with a window of one
// it would get a frame per round trip.
TEST(LatestFrame, AFarFastLinkIsNotHeldBelowItsRate) {
    FrameBudget budget(1 << 20);
    FrameAccount account(budget);
    // Frames written in 2 s of 1 kHz ticks at 60 Hz, each read `read_after` after its write,
    // the window set from `window_rtt`.
    const auto written = [&](std::int64_t window_rtt, std::int64_t read_after) {
        LatestFrame latest(account, 60, 1, true);
        latest.setLinkDelay(window_rtt);
        Kernel kernel;
        std::vector<std::pair<std::int64_t, std::uint64_t>> reads; // (when, seq) to come
        int count = 0;
        for (std::uint64_t seq = 1; seq <= 2000; ++seq) {
            const std::int64_t now = kStart + static_cast<std::int64_t>(seq) * kMs;
            while (!reads.empty() && reads.front().first <= now) {
                latest.frameRead(reads.front().second);
                reads.erase(reads.begin());
            }
            latest.replace(frame(seq));
            if (latest.gate(std::nullopt, kernel.check()) != Verdict::Write)
                continue;
            latest.attach(bytes(10));
            latest.take(false);
            reads.emplace_back(now + read_after, seq);
            ++count;
        }
        return count;
    };
    EXPECT_GE(written(100 * kMs, 100 * kMs), 119) << "60 Hz for 2 s over a 100 ms round trip";
    EXPECT_LE(written(0, 100 * kMs), 21) << "a window of one: a frame per round trip";
    EXPECT_GE(written(0, 0), 119) << "loopback: the rate, one frame on its way";
    LatestFrame window(account, 60, 1, true);
    EXPECT_EQ(window.window(), 1u);
    window.setLinkDelay(100 * kMs);
    EXPECT_EQ(window.window(), 7u) << "1 + 0.1 s x 60 Hz";
    window.setLinkDelay(2 * kMs);
    EXPECT_EQ(window.window(), 1u) << "2 ms at 60 Hz: 0.12 frames";
    window.setLinkDelay(10'000 * kMs);
    EXPECT_EQ(window.window(), LatestFrame::kMaxWindow);
}

TEST(LatestFrame, WithoutATickTheRetryLetsTheLastFrameGoByTheClock) {
    FrameBudget budget(1 << 20);
    FrameAccount account(budget);
    LatestFrame latest(account, 50, 1, false); // 20 ms
    Kernel kernel;
    latest.replace(frame(1));
    ASSERT_EQ(latest.gate(std::nullopt, kernel.check()), Verdict::Write);
    latest.attach(bytes(10));
    latest.take(true);
    latest.replace(frame(2)); // not due by its tick; then the daemon pauses
    const std::int64_t tick = kStart + 2 * kMs;
    EXPECT_EQ(latest.gate(std::nullopt, kernel.check()), Verdict::Wait);
    EXPECT_EQ(latest.gate(tick + 40 * kMs, kernel.check()), Verdict::Wait)
        << "a tick may still come: half the retry time has not passed";
    EXPECT_EQ(latest.gate(tick + LatestFrame::kRetryNs, kernel.check()), Verdict::Write);
}

TEST(LatestFrame, ASpentBudgetLeavesNothingWaiting) {
    FrameBudget budget(50);
    FrameAccount account(budget);
    LatestFrame latest(account, 0, 1, false);
    latest.replace(frame(1));
    EXPECT_FALSE(latest.attach(bytes(100)));
    EXPECT_FALSE(latest.holding());
    EXPECT_EQ(budget.used(), 0u);
    EXPECT_FALSE(latest.replace(frame(2))) << "nothing waited: no conflation";
    ASSERT_TRUE(latest.attach(bytes(40)));
    latest.clear();
    EXPECT_EQ(budget.used(), 0u);
}

TEST(LatestFrame, SaysFromWhichTickOnAFrameMatters) {
    FrameBudget budget(1 << 20);
    FrameAccount account(budget);
    Kernel kernel;
    LatestFrame every_tick(account, 0, 1, false);
    EXPECT_EQ(every_tick.wantsFrameAt(), 0);
    LatestFrame latest(account, 50, 1, false); // 20 ms
    EXPECT_EQ(latest.wantsFrameAt(), 0) << "the first frame goes at once";
    latest.replace(frame(1));
    ASSERT_EQ(latest.gate(std::nullopt, kernel.check()), Verdict::Write);
    latest.attach(bytes(10));
    latest.take(true);
    const std::int64_t due = latest.wantsFrameAt();
    EXPECT_GE(due, kStart + kMs + 17'500'000);
    EXPECT_LT(due, kStart + kMs + 37'500'000);
    latest.replace(frame(2)); // not due: held, but frames before `due` still do not matter
    EXPECT_EQ(latest.wantsFrameAt(), due);
    // A due frame held (the kernel holds the last one): every frame matters now, the next
    // replaces it (conflated) and the kernel is asked again.
    std::uint64_t seq = 3;
    while (kStart + static_cast<std::int64_t>(seq) * kMs < due)
        latest.replace(frame(seq++));
    latest.replace(frame(seq));
    kernel.busy = true;
    EXPECT_EQ(latest.gate(std::nullopt, kernel.check()), Verdict::Wait);
    EXPECT_LE(latest.wantsFrameAt(), frame(seq + 1)->tick_monotonic_ns());
    EXPECT_TRUE(latest.replace(frame(seq + 1)));
    EXPECT_LE(latest.wantsFrameAt(), frame(seq + 2)->tick_monotonic_ns());
}

// A renderer that reads nothing: the sweep sees a due frame held at every look for the grace,
// none written. A written frame starts the count again; a frame not yet due is no sign.
TEST(LatestFrame, UnreadOnlyAfterADueFrameWaitedTheWholeGrace) {
    FrameBudget budget(1 << 20);
    FrameAccount account(budget);
    LatestFrame latest(account, 0, 1, false);
    Kernel kernel;
    constexpr std::int64_t kGrace = 1'000 * kMs;
    EXPECT_FALSE(latest.unreadFor(kStart, kGrace)) << "nothing held";
    latest.replace(frame(1));
    kernel.busy = true; // the client's socket is full
    EXPECT_EQ(latest.gate(std::nullopt, kernel.check()), Verdict::Wait);
    EXPECT_FALSE(latest.unreadFor(kStart + 100 * kMs, kGrace)) << "the first look starts it";
    latest.replace(frame(500));
    EXPECT_FALSE(latest.unreadFor(kStart + 1'099 * kMs, kGrace));
    EXPECT_TRUE(latest.unreadFor(kStart + 1'100 * kMs, kGrace));

    // It reads again: the frame goes, and the count starts over.
    kernel.busy = false;
    ASSERT_EQ(latest.gate(std::nullopt, kernel.check()), Verdict::Write);
    ASSERT_TRUE(latest.attach(bytes(10)));
    latest.take(false);
    EXPECT_FALSE(latest.unreadFor(kStart + 1'200 * kMs, kGrace)) << "nothing held";
    latest.replace(frame(1'300));
    kernel.busy = true;
    EXPECT_FALSE(latest.unreadFor(kStart + 1'300 * kMs, kGrace));
    EXPECT_FALSE(latest.unreadFor(kStart + 2'200 * kMs, kGrace));
    EXPECT_TRUE(latest.unreadFor(kStart + 2'300 * kMs, kGrace));
}

// At 1 Hz a frame is not due most of the time: a held frame that is not due is no sign that
// the client stopped reading.
TEST(LatestFrame, AFrameNotYetDueIsNoSignOfAnUnreadClient) {
    FrameBudget budget(1 << 20);
    FrameAccount account(budget);
    LatestFrame latest(account, 1.0, 1, false);
    Kernel kernel;
    latest.replace(frame(1));
    ASSERT_EQ(latest.gate(std::nullopt, kernel.check()), Verdict::Write);
    ASSERT_TRUE(latest.attach(bytes(10)));
    latest.take(false);
    for (int ms = 10; ms < 900; ms += 100) {
        latest.replace(frame(static_cast<std::uint64_t>(ms)));
        EXPECT_FALSE(latest.unreadFor(kStart + 5'000 * kMs + ms * kMs, 100 * kMs)) << ms;
    }
}

// A link that carries one frame at a time: each takes `transmit` once those before it are
// through, then the path's `round_trip` until the client's FrameRead is back.
struct ModelLink {
    std::int64_t transmit, round_trip, free_at = 0;
    std::int64_t readAt(std::int64_t written) {
        free_at = std::max(free_at, written) + transmit;
        return free_at + round_trip;
    }
};

struct LinkRun {
    int frames = 0;             // written in the measured span
    std::int64_t worst_age = 0; // of those, the oldest at its read (tick to FrameRead)
    std::uint32_t window = 0;   // at the end
};

// `seconds` of 1 kHz ticks at 60 Hz through `link`, the window capped by `rtt`; measured
// after the first `warm_up` ms. `timed`: the session times writes and reads, as handd does.
LinkRun over(ModelLink link, std::int64_t rtt, int seconds, int warm_up, bool timed = true) {
    FrameBudget budget(1 << 20);
    FrameAccount account(budget);
    LatestFrame latest(account, 60, 1, true);
    latest.setLinkDelay(rtt);
    Kernel kernel;
    std::vector<std::pair<std::int64_t, std::uint64_t>> reads; // (when, seq), in order
    LinkRun run;
    const auto time = [&](std::int64_t t) { return timed ? t : LatestFrame::kNoTime; };
    for (std::uint64_t seq = 1; seq <= static_cast<std::uint64_t>(seconds) * 1000; ++seq) {
        const std::int64_t now = kStart + static_cast<std::int64_t>(seq) * kMs;
        while (!reads.empty() && reads.front().first <= now) {
            const auto [when, read] = reads.front();
            latest.frameRead(read, time(when));
            reads.erase(reads.begin());
            if (read > static_cast<std::uint64_t>(warm_up))
                run.worst_age = std::max(run.worst_age,
                                         when - (kStart + static_cast<std::int64_t>(read) * kMs));
        }
        latest.replace(frame(seq));
        if (latest.gate(std::nullopt, kernel.check()) != Verdict::Write)
            continue;
        latest.attach(bytes(10));
        latest.take(false, time(now));
        reads.emplace_back(link.readAt(now), seq);
        run.frames += seq > static_cast<std::uint64_t>(warm_up);
    }
    run.window = latest.window();
    return run;
}

// Over 2 Mbit/s a 6.3 kB frame takes 25 ms and its segment's RTT is that long: the RTT alone
// allows a window of two, which keeps a frame waiting behind another (ages of two transmit
// times). The loop times show the queue: one frame on its way, as old as its transmit time
// and the tick it waited for.
TEST(LatestFrame, ASlowLinkKeepsOneFrameOnItsWay) {
    const ModelLink slow{25 * kMs, kMs / 5};
    const LinkRun rtt_only = over(slow, 25 * kMs, 3, 500, false);
    EXPECT_EQ(rtt_only.window, 2u);
    EXPECT_GT(rtt_only.worst_age, 40 * kMs) << "two frames in the link";
    const LinkRun watched = over(slow, 25 * kMs, 3, 500);
    EXPECT_EQ(watched.window, 1u);
    EXPECT_LE(watched.worst_age, 27 * kMs) << "transmit time, the path and a tick";
    EXPECT_GE(watched.frames, 2500 / 26) << "and the link kept busy: 40 frames a second";
}

// A far link that drains fast keeps its window of 7 and its 60 Hz: its loop times are long
// but do not grow with the frames ahead.
TEST(LatestFrame, AFarFastLinkKeepsItsWindowWhenWatched) {
    const LinkRun far = over(ModelLink{kMs / 10, 100 * kMs}, 100 * kMs, 3, 500);
    EXPECT_EQ(far.window, 7u);
    EXPECT_GE(far.frames, 2500 * 60 / 1000 - 1);
    EXPECT_LE(far.worst_age, 102 * kMs);
}

// The limit goes down to the frames ahead of one that queued, tries one more after the hold,
// the hold doubling while tries queue; a try whose frames come back on time keeps it, and the
// limit climbs one frame per round trip back to its cap.
TEST(QueueWatch, HoldsTriesAndClimbsBack) {
    pacing::QueueWatch watch;
    const std::int64_t s = 1'000'000'000;
    EXPECT_EQ(watch.limit(), pacing::QueueWatch::kUnlimited);
    watch.read(0, 0, 4, 4, 25 * kMs);        // alone: the base, 25 ms
    watch.read(10 * kMs, 1, 4, 4, 60 * kMs); // behind one, 50 ms: late, once
    EXPECT_EQ(watch.limit(), pacing::QueueWatch::kUnlimited) << "one late read is no queue";
    watch.read(20 * kMs, 1, 4, 4, 70 * kMs); // twice in a row: queued
    EXPECT_EQ(watch.limit(), 1u);
    EXPECT_EQ(watch.queued(), 1u);
    watch.read(s, 0, 1, 4, s + 25 * kMs); // before the hold: no try
    EXPECT_EQ(watch.limit(), 1u);
    watch.read(11 * s, 0, 1, 4, 11 * s + 26 * kMs); // the hold is over: tries 2
    EXPECT_EQ(watch.limit(), 2u);
    watch.read(11 * s, 1, 2, 4, 11 * s + 50 * kMs);
    watch.read(11 * s, 1, 2, 4, 11 * s + 50 * kMs); // it queued: back, and hold 20 s
    EXPECT_EQ(watch.limit(), 1u);
    watch.read(30 * s, 0, 1, 4, 30 * s + 25 * kMs); // 19 s later: still held
    EXPECT_EQ(watch.limit(), 1u);
    watch.read(32 * s, 0, 1, 4, 32 * s + 25 * kMs); // 21 s: tries 2 again
    EXPECT_EQ(watch.limit(), 2u);
    watch.read(32 * s, 1, 2, 4, 32 * s + 26 * kMs); // on time: kept, and the next try at once
    EXPECT_EQ(watch.limit(), 3u);
    watch.read(32 * s, 2, 3, 4, 32 * s + 27 * kMs);
    EXPECT_EQ(watch.limit(), 4u);
    watch.read(32 * s, 3, 4, 4, 32 * s + 27 * kMs);
    EXPECT_EQ(watch.limit(), 4u) << "no more than the cap";
    EXPECT_EQ(watch.baseNs(), 25 * kMs);
}

// The limit goes down to what the loop times say the link carries: jitter on a far link costs
// it one frame, a slow link's queue all but one.
TEST(QueueWatch, LowersTheLimitToWhatTheLinkCarries) {
    pacing::QueueWatch far;
    far.read(0, 0, 7, 7, 100 * kMs);
    far.read(kMs, 6, 7, 7, kMs + 130 * kMs); // 30 ms late behind 6: 100 x 6 / 30 = 20
    far.read(kMs, 6, 7, 7, kMs + 130 * kMs);
    EXPECT_EQ(far.limit(), 6u) << "one fewer, no more";
    pacing::QueueWatch stalled;
    stalled.read(0, 0, 7, 7, 100 * kMs);
    stalled.read(kMs, 6, 7, 7, kMs + 300 * kMs); // 100 x 6 / 200 = 3
    stalled.read(kMs, 6, 7, 7, kMs + 300 * kMs);
    EXPECT_EQ(stalled.limit(), 3u);
    pacing::QueueWatch slow;
    slow.read(0, 0, 4, 4, 25 * kMs);
    slow.read(kMs, 3, 4, 4, kMs + 100 * kMs); // 25 x 3 / 75 = 1
    slow.read(kMs, 3, 4, 4, kMs + 100 * kMs);
    EXPECT_EQ(slow.limit(), 1u);
}
