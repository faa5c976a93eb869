// A foxglove.websocket.v1 test client over Boost.Beast (the tests' only Beast file).
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

namespace handd::testing {

class WsClient {
public:
    struct Message {
        bool text = false;
        std::string data;
    };
    // Connects to 127.0.0.1:`port` at `path`, offering `subprotocols`; throws on failure
    // (a refused upgrade included).
    explicit WsClient(int port, std::vector<std::string> subprotocols = {"foxglove.websocket.v1"},
                      const std::string& path = "/");
    ~WsClient();
    WsClient(const WsClient&) = delete;
    WsClient& operator=(const WsClient&) = delete;

    // The subprotocol the server chose.
    const std::string& protocol() const { return protocol_; }
    // false: nothing within `timeout` (the read stays pending for the next call) or closed.
    bool read(Message& out, std::chrono::milliseconds timeout);
    bool closed() const { return closed_; }
    void sendText(const std::string& text);
    void sendBinary(const std::string& bytes);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    std::string protocol_;
    bool closed_ = false;
};

// Subscribe to each of (subscription id, channel id, maxRateHz or 0) in one message.
std::string subscribeJson(const std::vector<std::tuple<int, int, double>>& subscriptions);

} // namespace handd::testing
