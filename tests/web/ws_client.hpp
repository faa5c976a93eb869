// A foxglove.websocket.v1 test client over Boost.Beast (the tests' only Beast file).
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

namespace handd::testing {

// How a test client reaches the gateway: plain, or TLS with the server's certificate checked
// against `ca_file` and `server_name` (also sent as SNI); `cookie`, a Cookie header to send.
struct Link {
    bool tls = false;
    std::string ca_file;
    std::string server_name = "localhost";
    std::string cookie;
    std::string source; // exchange(): the local address to connect from (127.0.0.2, ...)
};

class WsClient {
public:
    struct Message {
        bool text = false;
        std::string data;
    };
    // Connects to 127.0.0.1:`port` at `path`, offering `subprotocols`; throws on failure
    // (a refused certificate or upgrade included).
    explicit WsClient(int port, std::vector<std::string> subprotocols = {"foxglove.websocket.v1"},
                      const std::string& path = "/", const Link& link = {});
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

// `request` (raw bytes) to 127.0.0.1:`port` over `link`, and what comes back until the server
// closes or `timeout_ms`. Throws when the TLS handshake fails (std::runtime_error, OpenSSL's
// reason); "" when the connection failed.
std::string exchange(int port, const std::string& request, const Link& link, int timeout_ms = 5000);
// A TLS handshake over `link`, then `garbage` raw on the socket (not in TLS records): true when
// the server closes the connection within `timeout_ms`.
bool garbageAfterHandshake(int port, const Link& link, const std::string& garbage,
                           int timeout_ms = 10000);

// The first flight of a TLS client, a ClientHello for `server_name` (OpenSSL, memory BIOs).
std::string clientHello(const std::string& server_name = "localhost");

// Subscribe to each of (subscription id, channel id, maxRateHz or 0) in one message.
std::string subscribeJson(const std::vector<std::tuple<int, int, double>>& subscriptions);

} // namespace handd::testing
