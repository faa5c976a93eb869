// A blocking handd client over TCP or a Unix socket.
#include "clients/lib/client.hpp"

#include <cerrno>
#include <deque>
#include <functional>

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>

#include <stdexcept>

#include <asio.hpp>

#include "wire/framing.hpp"

namespace handd::client {

using Clock = std::chrono::steady_clock;
using Protocol = asio::generic::stream_protocol;

wire::Endpoint parseEndpoint(std::string_view text) {
    if (text.empty())
        return wire::defaultTcpEndpoint();
    return wire::Endpoint::parse(text);
}

namespace {

bool latest(const v1::Subscription& s) {
    return s.delivery() != v1::DELIVERY_EVERY_FRAME && !s.no_frames();
}

} // namespace

v1::Subscription helloSubscription(const Options& options) {
    v1::Subscription s = options.subscription;
    if (latest(s) && !(s.max_rate_hz() > 0.0) && options.max_rate_hz > 0.0)
        s.set_max_rate_hz(options.max_rate_hz);
    if (latest(s) && options.pace_latest)
        s.set_paced(true);
    return s;
}

class Client::Impl {
public:
    asio::io_context io;
    std::unique_ptr<Protocol::socket> socket;
    std::string endpoint;
    Options options;
    v1::Welcome welcome;
    std::optional<v1::Goodbye> goodbye;
    std::unique_ptr<wire::DelimitedReader> reader;
    std::uint64_t next_request = 1;
    std::deque<v1::ServerMessage> lookahead; // read past a conflated frame, not yet returned
    std::uint64_t conflated = 0;
    bool conflating = false; // LATEST and conflate_latest, from the handshake on
    bool pacing = false;     // the Welcome's subscription is paced: FrameRead after each frame

    void open(const wire::Endpoint& ep) {
        socket = std::make_unique<Protocol::socket>(io);
        std::error_code ec;
        if (ep.kind == wire::Endpoint::Tcp) {
            asio::ip::tcp::resolver resolver(io);
            auto results = resolver.resolve(ep.host, std::to_string(ep.port), ec);
            if (ec)
                throw std::runtime_error("resolve " + ep.toString() + ": " + ec.message());
            const int rcvbuf =
                latest(options.subscription) ? options.latest_receive_buffer_bytes : 0;
            for (const auto& r : results) {
                const Protocol::endpoint target(r.endpoint());
                socket = std::make_unique<Protocol::socket>(io);
                socket->open(target.protocol(), ec);
                if (ec)
                    continue;
                // Before connect: the window scale is agreed from it.
                if (rcvbuf > 0)
                    setsockopt(socket->native_handle(), SOL_SOCKET, SO_RCVBUF, &rcvbuf,
                               sizeof(rcvbuf));
                socket->connect(target, ec);
                if (!ec)
                    break;
            }
            if (!ec) {
                int one = 1;
                setsockopt(socket->native_handle(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
            }
        } else {
            socket->connect(Protocol::endpoint(asio::local::stream_protocol::endpoint(ep.path)),
                            ec);
        }
        if (ec) {
            socket.reset();
            throw std::runtime_error("connect " + ep.toString() + ": " + ec.message());
        }
        reader = std::make_unique<wire::DelimitedReader>(options.max_message_bytes);
    }

    // Waits for readability; false on timeout.
    bool waitReadable(std::chrono::milliseconds timeout) {
        pollfd p{socket->native_handle(), POLLIN, 0};
        const int ms = timeout.count() < 0 ? -1 : static_cast<int>(timeout.count());
        for (;;) {
            const int r = ::poll(&p, 1, ms);
            if (r < 0 && errno == EINTR)
                continue;
            return r > 0;
        }
    }

    // What the socket has now, without waiting; false when it closed or failed.
    bool drainSocket() {
        char buf[65536];
        for (int reads = 0; reads < 64; ++reads) {
            const ssize_t n = ::recv(socket->native_handle(), buf, sizeof(buf), MSG_DONTWAIT);
            if (n > 0) {
                reader->append(buf, static_cast<std::size_t>(n));
                if (static_cast<std::size_t>(n) < sizeof(buf))
                    return true;
                continue;
            }
            if (n < 0 && errno == EINTR)
                continue;
            return n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK);
        }
        return true;
    }

    // `out` is a frame: replaced by any newer frame already received, up to the first other
    // message, which waits in `lookahead` to keep the order.
    void conflate(v1::ServerMessage& out) {
        const bool open = drainSocket();
        for (;;) {
            std::string_view message;
            if (reader->next(message) != wire::DelimitedReader::Status::Message)
                break;
            v1::ServerMessage later;
            if (!later.ParseFromArray(message.data(), static_cast<int>(message.size())))
                throw std::runtime_error("server sent a message that does not parse");
            if (!later.has_frame()) {
                if (later.has_goodbye())
                    goodbye = later.goodbye();
                lookahead.push_back(std::move(later));
                break;
            }
            out = std::move(later);
            ++conflated;
        }
        if (!open && lookahead.empty())
            socket.reset(); // EOF seen: the next call says so
    }

    bool next(v1::ServerMessage& out, std::chrono::milliseconds timeout, std::string* raw) {
        if (!nextUnpaced(out, timeout, raw))
            return false;
        if (pacing && out.has_frame())
            frameRead(out.frame().seq());
        return true;
    }

    // Paced LATEST: the server writes the next frame once this says the last one was read. A
    // failed send is left to the reads, which see the connection end.
    void frameRead(std::uint64_t seq) {
        v1::ClientMessage m;
        m.mutable_frame_read()->set_seq(seq);
        const auto bytes = wire::encodeDelimited(m);
        std::error_code ignored;
        if (socket)
            asio::write(*socket, asio::buffer(bytes->data(), bytes->size()), ignored);
    }

    bool nextUnpaced(v1::ServerMessage& out, std::chrono::milliseconds timeout, std::string* raw) {
        if (!lookahead.empty() && !raw) {
            out = std::move(lookahead.front());
            lookahead.pop_front();
            return true;
        }
        if (!socket)
            return false;
        if (!raw && conflating) {
            if (!nextMessage(out, timeout, nullptr))
                return false;
            if (out.has_frame())
                conflate(out);
            return true;
        }
        return nextMessage(out, timeout, raw);
    }

    bool nextMessage(v1::ServerMessage& out, std::chrono::milliseconds timeout, std::string* raw) {
        if (!lookahead.empty()) {
            // Left by a conflating call; with `raw` its bytes are gone: encoded again.
            out = std::move(lookahead.front());
            lookahead.pop_front();
            if (raw) {
                raw->clear();
                const std::string body = out.SerializeAsString();
                wire::appendVarint(body.size(), *raw);
                raw->append(body);
            }
            return true;
        }
        if (!socket)
            return false;
        const auto deadline = Clock::now() + timeout;
        for (;;) {
            std::string_view message;
            const auto status = reader->next(message);
            if (status == wire::DelimitedReader::Status::Message) {
                if (!out.ParseFromArray(message.data(), static_cast<int>(message.size())))
                    throw std::runtime_error("server sent a message that does not parse");
                if (raw) {
                    raw->clear();
                    wire::appendVarint(message.size(), *raw);
                    raw->append(message);
                }
                if (out.has_goodbye())
                    goodbye = out.goodbye();
                return true;
            }
            if (status != wire::DelimitedReader::Status::NeedMore)
                throw std::runtime_error("server sent a bad or oversized length prefix");
            auto left =
                std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
            if (timeout.count() >= 0 && left.count() <= 0)
                return false;
            if (!waitReadable(timeout.count() < 0 ? timeout : left))
                return false;
            char buf[65536];
            std::error_code ec;
            const std::size_t n = socket->read_some(asio::buffer(buf), ec);
            if (ec) {
                socket.reset();
                return false;
            }
            reader->append(buf, n);
        }
    }

    void send(std::string_view bytes) {
        if (!socket)
            throw std::runtime_error("not connected");
        std::error_code ec;
        asio::write(*socket, asio::buffer(bytes.data(), bytes.size()), ec);
        if (ec)
            throw std::runtime_error("send: " + ec.message());
    }

    void handshake() {
        v1::ClientMessage m;
        auto& hello = *m.mutable_hello();
        hello.set_protocol_major(options.protocol_major);
        hello.set_protocol_minor(kProtocolMinor);
        hello.set_client_name(options.client_name);
        *hello.mutable_subscription() = helloSubscription(options);
        send(*wire::encodeDelimited(m));
        const auto deadline = Clock::now() + options.timeout;
        v1::ServerMessage reply;
        for (;;) {
            auto left =
                std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
            if (left.count() <= 0 || !next(reply, left, nullptr)) {
                if (goodbye)
                    throw std::runtime_error("server said goodbye: " + goodbye->message());
                throw std::runtime_error(socket ? "no Welcome within the timeout"
                                                : "server closed the connection before Welcome");
            }
            if (reply.has_goodbye())
                throw std::runtime_error("server said goodbye: " + reply.goodbye().message());
            if (reply.has_welcome()) {
                welcome = reply.welcome();
                conflating = options.conflate_latest && latest(options.subscription);
                pacing = welcome.subscription().paced();
                return;
            }
        }
    }
};

Client::Client()
    : impl_(std::make_unique<Impl>()) {}
Client::~Client() = default;

void Client::connect(std::string_view endpoint, const Options& options) {
    impl_->endpoint = std::string(endpoint);
    impl_->options = options;
    reconnect();
}

void Client::reconnect() {
    close();
    impl_->goodbye.reset();
    impl_->lookahead.clear();
    impl_->conflating = false;
    impl_->pacing = false;
    impl_->open(parseEndpoint(impl_->endpoint));
    impl_->handshake();
}

void Client::close() {
    if (impl_->socket) {
        std::error_code ignored;
        impl_->socket->shutdown(asio::socket_base::shutdown_both, ignored);
        impl_->socket->close(ignored);
        impl_->socket.reset();
    }
}

bool Client::connected() const {
    return impl_->socket != nullptr;
}
const v1::Welcome& Client::welcome() const {
    return impl_->welcome;
}
const std::optional<v1::Goodbye>& Client::goodbye() const {
    return impl_->goodbye;
}

bool Client::next(v1::ServerMessage& out, std::chrono::milliseconds timeout, std::string* raw) {
    return impl_->next(out, timeout, raw);
}

std::uint64_t Client::framesConflated() const {
    return impl_->conflated;
}

void Client::send(const v1::ClientMessage& message) {
    impl_->send(*wire::encodeDelimited(message));
}
void Client::sendRaw(std::string_view bytes) {
    impl_->send(bytes);
}

namespace {

// Reads until `wanted` accepts a message or the timeout passes (then throws `what`; a
// Goodbye received meanwhile is named instead). Frames and events read meanwhile are
// dropped: a caller waiting for a reply is not consuming the stream.
template <typename Wanted>
v1::ServerMessage awaitReply(Client& client, std::chrono::milliseconds timeout, Wanted wanted,
                             const std::function<std::string()>& what) {
    const auto deadline = Clock::now() + timeout;
    v1::ServerMessage reply;
    for (;;) {
        auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
        if (left.count() <= 0 || !client.next(reply, left))
            throw std::runtime_error(what());
        if (wanted(reply))
            return reply;
    }
}

} // namespace

v1::ControlReply Client::control(v1::Control control, std::chrono::milliseconds timeout) {
    if (control.request_id() == 0)
        control.set_request_id(impl_->next_request++);
    v1::ClientMessage m;
    *m.mutable_control() = control;
    send(m);
    const auto id = control.request_id();
    return awaitReply(
               *this, timeout,
               [id](const v1::ServerMessage& r) {
                   return r.has_control_reply() && r.control_reply().request_id() == id;
               },
               [this] {
                   return impl_->goodbye ? "server said goodbye: " + impl_->goodbye->message()
                                         : std::string("no ControlReply within the timeout");
               })
        .control_reply();
}

v1::Pong Client::ping(std::chrono::milliseconds timeout) {
    const auto sent = std::chrono::steady_clock::now().time_since_epoch().count();
    v1::ClientMessage m;
    m.mutable_ping()->set_client_time_ns(sent);
    send(m);
    return awaitReply(
               *this, timeout,
               [sent](const v1::ServerMessage& r) {
                   return r.has_pong() && r.pong().client_time_ns() == sent;
               },
               [] { return std::string("no Pong within the timeout"); })
        .pong();
}

} // namespace handd::client
