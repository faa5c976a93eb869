// The shared set-up of handd-web's stream tests: the real daemon on sim:roll-sphere, the gateway
// in front of it, and helpers to read its Foxglove-protocol messages.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "tests/integration/daemon_process.hpp"
#include "tests/web/gateway_process.hpp"
#include "tests/web/ws_client.hpp"

namespace handd::testing {

// Channel ids as handd-web advertises them (the advertise test checks them by topic).
inline constexpr int kFrameChannel = 1, kSceneChannel = 2, kEventChannel = 3, kStatusChannel = 4,
                     kWelcomeChannel = 5;

struct MessageData {
    std::uint32_t subscription = 0;
    std::uint64_t timestamp_ns = 0;
    std::string payload;
};

// A binary Message Data (opcode 1), or false.
inline bool messageData(const WsClient::Message& m, MessageData& out) {
    if (m.text || m.data.size() < 13 || static_cast<unsigned char>(m.data[0]) != 0x01)
        return false;
    std::memcpy(&out.subscription, m.data.data() + 1, 4);
    std::memcpy(&out.timestamp_ns, m.data.data() + 5, 8);
    out.payload = m.data.substr(13);
    return true;
}

// The next Message Data of `subscription` within `timeout`, skipping the rest.
inline bool nextData(WsClient& c, std::uint32_t subscription, MessageData& out,
                     std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    WsClient::Message m;
    while (std::chrono::steady_clock::now() < deadline) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
            deadline - std::chrono::steady_clock::now());
        if (!c.read(m, std::max(left, std::chrono::milliseconds(1))))
            if (c.closed())
                return false;
        if (messageData(m, out) && out.subscription == subscription)
            return true;
        m = {};
    }
    return false;
}

// tests/web/node's packages in the build tree (npm ci once); false with npm's output in `why`.
bool nodeModules(std::string& why);
// "NODE_PATH=... node tests/web/node/SCRIPT", for runCommand.
std::string nodeCommand(const std::string& script);

class WebStream : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        daemon_ = new DaemonProcess();
        // Over the Unix socket, as the same user: StatusRequest needs no token there.
        gateway_ = new GatewayProcess(daemon_->unix(), {"--stall-timeout", "5"});
    }
    static void TearDownTestSuite() {
        delete gateway_;
        delete daemon_;
    }
    static DaemonProcess* daemon_;
    static GatewayProcess* gateway_;
};

} // namespace handd::testing
