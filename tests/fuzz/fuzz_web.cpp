// Fuzz target: handd-web's reading of client input. The first byte picks the entry point: a
// WebSocket text message through parseClientOp and a connection's Outbox (subscribe, ack,
// unsubscribe, then what it would write), or an HTTP target through serveStatic's checks.
// Anything accepted is within the documented bounds; no file outside the page's folder is
// ever served.
#include <memory>
#include <string>

#include "clients/web/core/channels.hpp"
#include "clients/web/core/outbox.hpp"
#include "clients/web/core/static_files.hpp"
#include "tests/fuzz/fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace handd;
    using namespace handd::web;
    if (size < 1)
        return 0;
    const std::string_view input = fuzz::text(data + 1, size - 1);
    if (data[0] % 2 == 0) {
        const ClientOp op = parseClientOp(input);
        fuzz::require(op.subscribe.size() <= kMaxItemsPerOp);
        fuzz::require(op.unsubscribe.size() <= kMaxItemsPerOp);
        Outbox outbox;
        std::size_t accepted = 0;
        for (const auto& item : op.subscribe) {
            fuzz::require(item.max_rate_hz >= 0.0);
            if (outbox.subscribe(item).empty()) {
                ++accepted;
                fuzz::require(channelFromId(item.channel_id).has_value());
            }
        }
        fuzz::require(accepted <= Outbox::Limits{}.max_subscriptions);
        if (op.kind == ClientOp::Kind::Ack)
            fuzz::require(op.unsubscribe.size() == 1);
        for (const auto id : op.unsubscribe)
            (void)outbox.ack(id);
        auto payload = std::make_shared<Payload>();
        payload->bytes.assign(input.substr(0, 4096));
        for (int c = 1; c <= kChannelCount; ++c)
            fuzz::require(outbox.offer(static_cast<Channel>(c), payload, 0));
        // Every message waiting is written at most once: the outbox empties.
        for (std::size_t i = 0; i < 4 * kMaxItemsPerOp && outbox.next(); ++i) {
        }
        for (const auto id : op.unsubscribe)
            (void)outbox.unsubscribe(id);
        fuzz::require(outbox.queuedBytes() <= Outbox::Limits{}.max_queued_bytes);
        return 0;
    }
    const StaticFile f = serveStatic({HANDD_WEB_PAGE_DIR, HANDD_WEB_PAGE_DIR "/js"}, input);
    fuzz::require(f.status == 200 || f.status == 400 || f.status == 403 || f.status == 404 ||
                  f.status == 413);
    if (f.status == 200) {
        fuzz::require(input.size() <= kMaxTargetBytes);
        fuzz::require(input.find("..") == std::string_view::npos ||
                      input.find('?') < input.find(".."));
        fuzz::require(f.body.size() <= kMaxStaticFileBytes);
    }
    return 0;
}
