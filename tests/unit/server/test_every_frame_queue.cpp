// EveryFrameQueue alone: the bounds, what overflow drops, the loss record, the losing spell.
// links: handd_server
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "daemon/server/every_frame_queue.hpp"

using namespace handd;
using namespace handd::server;
using namespace std::chrono_literals;

namespace {

wire::SharedBytes bytes(std::size_t n, char c = 'f') {
    return std::make_shared<const std::string>(n, c);
}

const EveryFrameQueue::Clock::time_point kT0{std::chrono::seconds(1000)};

std::vector<std::size_t> popAllSizes(EveryFrameQueue& q) {
    std::vector<std::size_t> out;
    while (!q.empty())
        out.push_back(q.pop()->size());
    return out;
}

} // namespace

TEST(EveryFrameQueue, KeepsEveryFrameInOrderWithinItsBounds) {
    FrameBudget budget(1 << 20);
    FrameAccount account(budget);
    EveryFrameQueue q(account, 8, 1 << 20, 1);
    q.startAt(0);
    for (std::uint64_t seq = 1; seq <= 5; ++seq)
        EXPECT_EQ(q.offer(seq, bytes(100 + seq), kT0), 0u);
    EXPECT_EQ(q.size(), 5u);
    EXPECT_EQ(account.held(), 101u + 102 + 103 + 104 + 105);
    EXPECT_EQ(budget.used(), account.held());
    EXPECT_FALSE(q.takeLoss());
    // Popped frames are in flight: still charged, until the writer releases them.
    EXPECT_EQ(popAllSizes(q), (std::vector<std::size_t>{101, 102, 103, 104, 105}));
    EXPECT_EQ(account.held(), 515u);
}

TEST(EveryFrameQueue, OverflowDropsTheOldestAndRecordsWhatWasLost) {
    FrameBudget budget(1 << 20);
    FrameAccount account(budget);
    EveryFrameQueue q(account, 3, 1 << 20, 1);
    q.startAt(0);
    std::uint64_t lost = 0;
    for (std::uint64_t seq = 1; seq <= 7; ++seq)
        lost += q.offer(seq, bytes(10), kT0);
    EXPECT_EQ(lost, 4u);
    EXPECT_EQ(q.size(), 3u);
    EXPECT_EQ(account.held(), 30u); // the dropped frames' charge went back
    const auto loss = q.takeLoss();
    ASSERT_TRUE(loss);
    EXPECT_EQ(loss->count, 4u);
    EXPECT_EQ(loss->first_seq, 1u);
    EXPECT_EQ(loss->last_seq, 4u);
    EXPECT_FALSE(q.takeLoss()) << "the record starts afresh";
}

TEST(EveryFrameQueue, TheSessionsByteBoundCountsFramesInFlight) {
    FrameBudget budget(1 << 20);
    FrameAccount account(budget);
    EveryFrameQueue q(account, 100, 250, 1);
    q.startAt(0);
    q.offer(1, bytes(100), kT0);
    q.offer(2, bytes(100), kT0);
    q.pop(); // frame 1 in flight: its 100 bytes still count
    EXPECT_EQ(q.offer(3, bytes(100), kT0), 1u) << "frame 2 must go to make room";
    EXPECT_EQ(q.size(), 1u);
    EXPECT_EQ(account.held(), 200u);
    // The bound makes room; it does not refuse a frame when nothing else is held.
    account.release(100);                       // frame 1 written
    EXPECT_EQ(q.offer(4, bytes(300), kT0), 1u); // frame 3 goes
    EXPECT_EQ(q.size(), 1u);
    EXPECT_EQ(account.held(), 300u);
    const auto loss = q.takeLoss();
    ASSERT_TRUE(loss);
    EXPECT_EQ(loss->count, 2u);
    EXPECT_EQ(loss->first_seq, 2u);
    EXPECT_EQ(loss->last_seq, 3u);
}

TEST(EveryFrameQueue, TheSharedBudgetSpentDropsTheOldestToo) {
    FrameBudget budget(250);
    FrameAccount other(budget);
    ASSERT_TRUE(other.charge(100)); // another session's frames
    FrameAccount account(budget);
    EveryFrameQueue q(account, 100, 1 << 20, 1);
    q.startAt(0);
    EXPECT_EQ(q.offer(1, bytes(100), kT0), 0u);
    EXPECT_EQ(q.offer(2, bytes(100), kT0), 1u); // 300 > 250: frame 1 goes
    EXPECT_EQ(q.size(), 1u);
    EXPECT_EQ(budget.used(), 200u);
    // A frame the budget cannot take even with the queue empty is itself the loss.
    EXPECT_EQ(q.offer(3, bytes(200), kT0), 2u);
    EXPECT_TRUE(q.empty());
    const auto loss = q.takeLoss();
    ASSERT_TRUE(loss);
    EXPECT_EQ(loss->count, 3u);
    EXPECT_EQ(loss->first_seq, 1u);
    EXPECT_EQ(loss->last_seq, 3u);
    q.offer(4, bytes(100), kT0);
    q.clear();
    EXPECT_EQ(account.held(), 0u);
    EXPECT_EQ(budget.used(), 100u);
}

TEST(EveryFrameQueue, AGapInTheSeqsOfferedIsALossButNoSpell) {
    FrameBudget budget(1 << 20);
    FrameAccount account(budget);
    EveryFrameQueue q(account, 100, 1 << 20, 1);
    q.startAt(10); // streaming from after frame 10
    EXPECT_EQ(q.offer(11, bytes(5), kT0), 0u);
    EXPECT_EQ(q.offer(15, bytes(5), kT0), 3u); // 12, 13, 14 lost before the fan-out
    const auto loss = q.takeLoss();
    ASSERT_TRUE(loss);
    EXPECT_EQ(loss->count, 3u);
    EXPECT_EQ(loss->first_seq, 12u);
    EXPECT_EQ(loss->last_seq, 14u);
    EXPECT_FALSE(q.losingLongerThan(0ms, kT0 + 1h)) << "not the client's fault";
    // A frame published before the session streamed, still in the hand-off: no gap.
    EveryFrameQueue late(account, 100, 1 << 20, 1);
    late.startAt(100);
    EXPECT_EQ(late.offer(95, bytes(5), kT0), 0u);
    EXPECT_EQ(late.offer(101, bytes(5), kT0), 0u);
    EXPECT_FALSE(late.takeLoss());
}

TEST(EveryFrameQueue, GapsAreCountedOnTheDecimationGrid) {
    FrameBudget budget(1 << 20);
    FrameAccount account(budget);
    EveryFrameQueue q(account, 100, 1 << 20, 5);
    q.startAt(12); // the mark rounds down to 10
    EXPECT_EQ(q.offer(15, bytes(5), kT0), 0u);
    EXPECT_EQ(q.offer(30, bytes(5), kT0), 2u); // 20 and 25
    const auto loss = q.takeLoss();
    ASSERT_TRUE(loss);
    EXPECT_EQ(loss->count, 2u);
    EXPECT_EQ(loss->first_seq, 20u);
    EXPECT_EQ(loss->last_seq, 25u);
}

TEST(EveryFrameQueue, ALosingSpellEndsAfterAQuarterSecondWithoutLoss) {
    FrameBudget budget(1 << 20);
    FrameAccount account(budget);
    EveryFrameQueue q(account, 1, 1 << 20, 1);
    q.startAt(0);
    std::uint64_t seq = 0;
    auto t = kT0;
    // A loss every 200 ms for 11 s: one spell.
    for (; t < kT0 + 11s; t += 200ms)
        q.offer(++seq, bytes(5), t);
    EXPECT_TRUE(q.losingLongerThan(10s, t));
    EXPECT_FALSE(q.losingLongerThan(12s, t));
    // 300 ms without a loss, then one: a new spell.
    t += 300ms;
    q.pop();
    q.offer(++seq, bytes(5), t);
    q.offer(++seq, bytes(5), t);
    EXPECT_FALSE(q.losingLongerThan(10s, t + 1s));
    EXPECT_TRUE(q.losingLongerThan(500ms, t + 1s));
}

// A session of object deltas: each frame depends on the one queued before it, so overflow
// loses the frame offered, never one queued; the loss is told once the frames before it went.
TEST(EveryFrameQueue, ChainedOverflowLosesTheFrameOfferedAndTellsAfterTheQueued) {
    FrameBudget budget(1 << 20);
    FrameAccount account(budget);
    EveryFrameQueue q(account, 3, 1 << 20, 1, /*chained=*/true);
    q.startAt(0);
    for (std::uint64_t seq = 1; seq <= 3; ++seq)
        EXPECT_EQ(q.offer(seq, bytes(10 * seq), kT0), 0u);
    EXPECT_EQ(q.lastQueuedSeq(), 3u);
    EXPECT_EQ(q.offer(4, bytes(40), kT0), 1u);
    EXPECT_EQ(q.offer(5, bytes(50), kT0), 1u);
    EXPECT_EQ(q.lastQueuedSeq(), 3u) << "the next frame is written since 3";
    EXPECT_FALSE(q.takeLoss()) << "frames 1-3 go before the report of 4-5";
    EXPECT_EQ(q.pop()->size(), 10u);
    EXPECT_EQ(q.pop()->size(), 20u);
    EXPECT_FALSE(q.takeLoss());
    EXPECT_EQ(q.pop()->size(), 30u);
    const auto loss = q.takeLoss();
    ASSERT_TRUE(loss);
    EXPECT_EQ(loss->count, 2u);
    EXPECT_EQ(loss->first_seq, 4u);
    EXPECT_EQ(loss->last_seq, 5u);
    account.releaseAll();
    EXPECT_EQ(q.offer(6, bytes(60), kT0), 0u);
    EXPECT_EQ(q.lastQueuedSeq(), 6u);
}

TEST(EveryFrameQueue, ChainedBudgetSpentLosesTheFrameOfferedToo) {
    FrameBudget budget(100);
    FrameAccount account(budget);
    EveryFrameQueue q(account, 64, 1 << 20, 1, true);
    q.startAt(0);
    EXPECT_EQ(q.offer(1, bytes(60), kT0), 0u);
    EXPECT_EQ(q.offer(2, bytes(60), kT0), 1u) << "no room: 2 is lost, 1 stays";
    EXPECT_EQ(q.size(), 1u);
    EXPECT_EQ(q.lastQueuedSeq(), 1u);
    EXPECT_EQ(popAllSizes(q), (std::vector<std::size_t>{60}));
}
