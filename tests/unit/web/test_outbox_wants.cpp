// handd-web's outbox: when it would take a channel's next message (the source builds frames
// and scene updates only for those ticks).
// links: handd_web_core
#include <memory>
#include <optional>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "clients/web/core/outbox.hpp"

using namespace handd;
using web::Channel;
using web::Outbox;

namespace {

constexpr std::int64_t kMs = 1'000'000;

web::SubscribeItem item(std::uint32_t id, Channel channel, double rate_hz = 0.0,
                        bool acked = false) {
    web::SubscribeItem s;
    s.id = id;
    s.channel_id = static_cast<std::uint64_t>(channel);
    s.max_rate_hz = rate_hz;
    s.acked = acked;
    return s;
}

web::PayloadPtr payload(int n) {
    auto p = std::make_shared<web::Payload>();
    p->bytes = std::to_string(n);
    return p;
}

} // namespace

TEST(OutboxWants, EachKindOfSubscription) {
    Outbox o;
    EXPECT_EQ(o.wantedAt(Channel::Frame), Outbox::kNever); // nobody
    ASSERT_EQ(o.subscribe(item(1, Channel::Event)), "");
    EXPECT_EQ(o.wantedAt(Channel::Event), Outbox::kNow); // every message is queued
    EXPECT_EQ(o.wantedAt(Channel::Frame), Outbox::kNever);
    ASSERT_EQ(o.subscribe(item(2, Channel::Scene, 10.0)), ""); // 100 ms
    EXPECT_LE(o.wantedAt(Channel::Scene), 0);                  // due from the start
    ASSERT_TRUE(o.offer(Channel::Scene, payload(1), 5 * kMs));
    EXPECT_EQ(o.wantedAt(Channel::Scene), Outbox::kNow); // waiting: a newer one replaces it
    ASSERT_TRUE(o.next().has_value());
    EXPECT_EQ(o.wantedAt(Channel::Scene), 100 * kMs); // written: the next is due a period on
    ASSERT_EQ(o.subscribe(item(3, Channel::Scene)), "");
    EXPECT_EQ(o.wantedAt(Channel::Scene), Outbox::kNow); // another wants every one
    ASSERT_TRUE(o.unsubscribe(3));
    EXPECT_EQ(o.wantedAt(Channel::Scene), 100 * kMs);
    ASSERT_EQ(o.subscribe(item(4, Channel::Frame, 0.0, true)), "");
    EXPECT_EQ(o.wantedAt(Channel::Frame), Outbox::kNow);
    ASSERT_TRUE(o.offer(Channel::Frame, payload(2), 6 * kMs));
    const auto written = o.next();
    ASSERT_TRUE(written.has_value());
    EXPECT_EQ(written->subscription, 4u);
    EXPECT_EQ(o.wantedAt(Channel::Frame), Outbox::kNever); // until the client's ack
    ASSERT_TRUE(o.ack(4));
    EXPECT_EQ(o.wantedAt(Channel::Frame), Outbox::kNow);
}

// Over random rates, acks and offer times: a message offered when wantedAt() said it was time
// is taken (no frame built for nobody), and one offered before is not, unless the subscription
// waits for the client's ack: it would hold the message until then, and the one built after
// the ack is newer (an ack says it is wanted again: EachKindOfSubscription). The client acks at
// once or only after the next offer: what was held is seen then.
TEST(OutboxWants, AnOfferIsTakenWhenWanted) {
    std::mt19937 rng(25);
    const double rates[] = {0.0, 0.0, 30.0, 60.0, 100.0, 1000.0};
    std::uniform_int_distribution<int> rate(0, 5), gap(0, 40), coin(0, 2);
    int held_checks = 0, wanted_count = 0, unwanted_count = 0;
    for (int round = 0; round < 300; ++round) {
        Outbox o;
        const bool acked = coin(rng) != 0;
        const Channel channel = coin(rng) == 0 ? Channel::Scene : Channel::Frame;
        ASSERT_EQ(o.subscribe(item(7, channel, rates[rate(rng)], acked)), "");
        std::int64_t t = 0;
        bool in_flight = false;
        struct Check {
            web::PayloadPtr payload;
            bool wanted = false;
            bool unacked = false; // a message was in flight when it was offered
        };
        const auto check = [&](const Check& c, bool taken, int step) {
            if (c.wanted) {
                EXPECT_TRUE(taken) << "round " << round << " step " << step << ": built for nobody";
            } else if (!c.unacked) {
                EXPECT_FALSE(taken) << "round " << round << " step " << step << ": not built";
            }
            return c.wanted == taken;
        };
        std::optional<Check> pending; // offered while a message was unacked: seen at the ack
        // The client's ack, then what is written: whether `p` was.
        const auto ackAndWrite = [&](const web::PayloadPtr& p) {
            if (in_flight) {
                EXPECT_TRUE(o.ack(7));
                in_flight = false;
            }
            bool taken = false;
            while (const auto m = o.next()) {
                taken = taken || m->payload == p;
                in_flight = acked;
            }
            return taken;
        };
        for (int step = 0; step < 200; ++step) {
            if (pending) {
                check(*pending, ackAndWrite(pending->payload), step);
                ++held_checks;
                pending.reset();
            }
            t += gap(rng) * kMs / 4;
            const Check c{payload(step), o.wantedAt(channel) <= t, in_flight};
            (c.wanted ? wanted_count : unwanted_count) += 1;
            ASSERT_TRUE(o.offer(channel, c.payload, t));
            if (in_flight && coin(rng) == 0) {
                pending = c;
                continue;
            }
            check(c, ackAndWrite(c.payload), step);
        }
    }
    // Every branch was taken, many times.
    EXPECT_GT(held_checks, 1000);
    EXPECT_GT(wanted_count, 10000);
    EXPECT_GT(unwanted_count, 5000);
}
