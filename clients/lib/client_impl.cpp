// The client's socket: connect, handshake, reads (the conflating one of LATEST), writes.
#include "clients/lib/client_impl.hpp"

#include <algorithm>
#include <cerrno>
#include <stdexcept>

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>

#include <asio.hpp>

#include "clients/lib/frame_check.hpp"
#include "clients/lib/object_scan.hpp"

namespace handd::client {

using Clock = std::chrono::steady_clock;

wire::Endpoint parseEndpoint(std::string_view text) {
    if (text.empty())
        return wire::defaultTcpEndpoint();
    return wire::Endpoint::parse(text);
}

void Client::Impl::open(const wire::Endpoint& ep) {
    socket = std::make_unique<Protocol::socket>(io);
    std::error_code ec;
    if (ep.kind == wire::Endpoint::Tcp) {
        asio::ip::tcp::resolver resolver(io);
        auto results = resolver.resolve(ep.host, std::to_string(ep.port), ec);
        if (ec)
            throw std::runtime_error("resolve " + ep.toString() + ": " + ec.message());
        const int rcvbuf =
            latestDelivery(options.subscription) ? options.latest_receive_buffer_bytes : 0;
        for (const auto& r : results) {
            const Protocol::endpoint target(r.endpoint());
            socket = std::make_unique<Protocol::socket>(io);
            socket->open(target.protocol(), ec);
            if (ec)
                continue;
            // Before connect: the window scale is agreed from it.
            if (rcvbuf > 0)
                setsockopt(socket->native_handle(), SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof(rcvbuf));
            socket->connect(target, ec);
            if (!ec)
                break;
        }
        if (!ec) {
            int one = 1;
            setsockopt(socket->native_handle(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
        }
    } else {
        socket->connect(Protocol::endpoint(asio::local::stream_protocol::endpoint(ep.path)), ec);
    }
    if (ec) {
        socket.reset();
        throw std::runtime_error("connect " + ep.toString() + ": " + ec.message());
    }
    tls.reset();
    if (ep.tls) {
        try {
            tls = std::make_unique<TlsLink>(socket->native_handle(), ep.host, options.tls_ca_file,
                                            options.timeout, options.tls_cert_file,
                                            options.tls_key_file);
        } catch (const std::exception& e) {
            socket.reset();
            throw std::runtime_error("connect " + ep.toString() + ": " + e.what());
        }
    }
    reader = std::make_unique<wire::DelimitedReader>(options.max_message_bytes);
}

void Client::Impl::handshake() {
    v1::ClientMessage m;
    auto& hello = *m.mutable_hello();
    hello.set_protocol_major(protocol_major);
    hello.set_protocol_minor(protocol_minor);
    hello.set_client_name(options.client_name);
    // The control token also opens the stream: a client given only that one needs no other.
    hello.set_read_token(options.read_token.empty() ? options.auth_token : options.read_token);
    *hello.mutable_subscription() = helloSubscription(options);
    send(*wire::encodeDelimited(m));
    const auto deadline = Clock::now() + options.timeout;
    v1::ServerMessage reply;
    for (;;) {
        auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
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
            conflating = options.conflate_latest && latestDelivery(options.subscription);
            pacing = welcome.subscription().paced();
            keeping_scene = carriesObjects(helloSubscription(options));
            return;
        }
    }
}

void Client::Impl::send(std::string_view bytes) {
    if (!socket)
        throw std::runtime_error("not connected");
    std::error_code ec;
    writeAll(bytes, ec);
    if (ec)
        throw std::runtime_error("send: " + ec.message());
}

void Client::Impl::writeAll(std::string_view bytes, std::error_code& ec) {
    if (!tls)
        return static_cast<void>(
            asio::write(*socket, asio::buffer(bytes.data(), bytes.size()), ec));
    std::string error;
    if (!tls->write(bytes, error))
        ec = std::make_error_code(std::errc::connection_aborted);
}

void Client::Impl::dropSocket() {
    tls.reset();
    socket.reset();
}

long Client::Impl::readNow(char* into, std::size_t size) {
    if (tls)
        return tls->readSome(into, size);
    for (;;) {
        const ssize_t n = ::recv(socket->native_handle(), into, size, MSG_DONTWAIT);
        if (n > 0)
            return n;
        if (n < 0 && errno == EINTR)
            continue;
        return n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK) ? 0 : -1;
    }
}

bool Client::Impl::next(v1::ServerMessage& out, std::chrono::milliseconds timeout,
                        std::string* raw) {
    if (!nextUnpaced(out, timeout, raw))
        return false;
    if (pacing && out.has_frame())
        frameRead(out.frame().seq());
    return true;
}

// Paced LATEST: the server writes the next frame once this says the last one was read.
void Client::Impl::frameRead(std::uint64_t seq) {
    v1::ClientMessage m;
    m.mutable_frame_read()->set_seq(seq);
    sendQuietly(m);
}

// A failed send is left to the reads, which see the connection end.
void Client::Impl::sendQuietly(const v1::ClientMessage& message) {
    const auto bytes = wire::encodeDelimited(message);
    std::error_code ignored;
    if (socket)
        writeAll(*bytes, ignored);
}

// A change missed (a frame's base is not the frame before) is mended by the next COMPLETE
// frame, which a daemon of minor 8 sends when asked; asked once, not at every frame after.
void Client::Impl::observe(const v1::Frame& frame) {
    if (!keeping_scene)
        return;
    const auto update = scene.apply(frame);
    ++observed_since_handout_;
    if (update == KeptScene::Update::Replaced) {
        scene_requested = false;
        replaced_since_handout_ = true;
        changed_since_handout_.clear();
    } else if (update == KeptScene::Update::Applied) {
        for (const auto& o : frame.objects())
            changed_since_handout_.push_back(scene.indexOf(o.id()));
    } else if (update == KeptScene::Update::Lost) {
        requestScene();
    }
}

void Client::Impl::resetScene() {
    scene.clear();
    keeping_scene = false;
    scene_requested = false;
    observed_since_handout_ = 0;
    changed_since_handout_.clear();
    replaced_since_handout_ = false;
    handed_out_seq_ = 0;
}

void Client::Impl::handOut(v1::Frame& frame) {
    if (!keeping_scene)
        return;
    const bool missed = observed_since_handout_ > 1; // frames read that were not handed out
    const bool replaced = replaced_since_handout_;
    observed_since_handout_ = 0;
    replaced_since_handout_ = false;
    const std::uint64_t before = handed_out_seq_;
    handed_out_seq_ = frame.seq();
    // COMPLETE and UNSPECIFIED frames have every object already; a CHANGED one before any
    // COMPLETE (no table to fill it from), or while the table is not current, is left as it
    // came (but for complete_objects: the last poses known).
    if (frame.objects_scope() != v1::OBJECTS_SCOPE_CHANGED || scene.seq() == 0) {
        changed_since_handout_.clear();
        return;
    }
    if (options.complete_objects || (missed && replaced && scene.current())) {
        if (handed_frame_ && handed_frame_->objects_size() > frame.objects_size())
            frame.mutable_objects()->Swap(handed_frame_->mutable_objects());
        scene.fill(frame);
    } else if (missed && scene.current()) {
        // The changes of the frames not handed out, at their newest, with this one's.
        auto& positions = changed_since_handout_;
        std::sort(positions.begin(), positions.end());
        positions.erase(std::unique(positions.begin(), positions.end()), positions.end());
        auto* out = frame.mutable_objects();
        out->Clear();
        for (const int i : positions)
            out->Add()->CopyFrom(scene.objects().Get(i));
        frame.set_objects_base_seq(before);
    }
    changed_since_handout_.clear();
}

bool Client::Impl::keepHandedFrame(v1::ServerMessage& out) {
    // Only a frame of many objects: a small one (and without complete_objects the frames are
    // as sent, small) is better freed by the parse first, whose allocations then reuse its
    // memory at once (handd-web's gateway at 1 kHz spent 8 % more keeping it).
    constexpr int kManyObjects = 64;
    if (!keeping_scene || !options.complete_objects || !out.has_frame() ||
        out.frame().objects_size() < kManyObjects)
        return false;
    handed_frame_.reset(out.release_frame());
    return true;
}

void Client::Impl::giveBackHandedFrame(v1::ServerMessage& out) {
    if (handed_frame_)
        out.set_allocated_frame(handed_frame_.release());
}

void Client::Impl::requestScene() {
    if (scene_requested || welcome.protocol_minor() < 8)
        return;
    v1::ClientMessage m;
    m.mutable_scene_request();
    sendQuietly(m);
    scene_requested = true;
}

// A frame conflation drops carries changes the next one does not repeat: its objects are read.
void Client::Impl::observeUnparsed(std::string_view frame_message) {
    if (!keeping_scene)
        return;
    if (scanFrameObjects(frame_message, scan_frame_, scan_bytes_)) {
        observe(scan_frame_);
        return;
    }
    // Unreadable, as a parse would have found had anyone read it: its changes are unknown.
    scene.invalidate();
    requestScene();
}

bool Client::Impl::nextUnpaced(v1::ServerMessage& out, std::chrono::milliseconds timeout,
                               std::string* raw) {
    if (!raw && !lookahead.empty()) {
        out = std::move(lookahead.front());
        lookahead.pop_front();
        return true;
    }
    if (!socket)
        return false;
    if (!raw && conflating)
        return nextNewest(out, timeout);
    return nextMessage(out, timeout, raw);
}

void Client::Impl::parse(std::string_view bytes, v1::ServerMessage& out) {
    if (!out.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())))
        throw std::runtime_error("server sent a message that does not parse");
    if (out.has_goodbye())
        goodbye = out.goodbye();
}

bool Client::Impl::nextMessage(v1::ServerMessage& out, std::chrono::milliseconds timeout,
                               std::string* raw) {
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
            parse(message, out);
            if (out.has_frame())
                observe(out.frame());
            if (raw) {
                raw->clear();
                wire::appendVarint(message.size(), *raw);
                raw->append(message);
            }
            return true;
        }
        if (status != wire::DelimitedReader::Status::NeedMore)
            throw std::runtime_error("server sent a bad or oversized length prefix");
        auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
        if (timeout.count() >= 0 && left.count() <= 0)
            return false;
        if (!waitReadable(timeout.count() < 0 ? timeout : left))
            return false;
        char buf[65536];
        const long n = readNow(buf, sizeof(buf));
        if (n < 0) {
            dropSocket();
            return false;
        }
        reader->append(buf, static_cast<std::size_t>(n));
    }
}

// LATEST: everything the socket has is read first; of the frames up to the first other
// message only the newest is returned, and that other message waits in `lookahead`, so events
// and replies keep their order and none is skipped. A message certainlyFrame() says is a
// frame is dropped unparsed when a newer one follows; any other is parsed to know what it
// is, so nothing that parses as an event or a reply is ever dropped for a frame (a peek at
// the first byte would drop a message that sets `frame` and then `event`, an event).
bool Client::Impl::nextNewest(v1::ServerMessage& out, std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    bool open = drainSocket();
    for (;;) {
        // The newest frame so far: its bytes (valid until the reader is appended to, which
        // only happens once every view is parsed or dropped), or `out` when it had to be
        // parsed to be known as a frame.
        std::optional<std::string_view> newest;
        bool newest_in_out = false;
        for (;;) {
            std::string_view message;
            const auto status = reader->next(message);
            if (status == wire::DelimitedReader::Status::NeedMore)
                break;
            if (status != wire::DelimitedReader::Status::Message)
                throw std::runtime_error("server sent a bad or oversized length prefix");
            if (certainlyFrame(message)) {
                if (newest)
                    observeUnparsed(*newest);
                newest = message;
                newest_in_out = false;
                continue;
            }
            v1::ServerMessage parsed;
            parse(message, parsed);
            if (parsed.has_frame()) {
                if (newest)
                    observeUnparsed(*newest);
                observe(parsed.frame());
                out = std::move(parsed);
                newest.reset();
                newest_in_out = true;
                continue;
            }
            if (!newest && !newest_in_out) {
                out = std::move(parsed);
                return true;
            }
            lookahead.push_back(std::move(parsed));
            break;
        }
        if (newest) {
            parse(*newest, out);
            observe(out.frame());
            return true;
        }
        if (newest_in_out)
            return true;
        if (!open) {
            dropSocket(); // EOF or a failed read: connected() says so
            return false;
        }
        const auto left =
            std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
        if (timeout.count() >= 0 && left.count() <= 0)
            return false;
        if (!waitReadable(timeout.count() < 0 ? timeout : left))
            return false;
        open = drainSocket();
    }
}

// Waits for readability; false on timeout.
bool Client::Impl::waitReadable(std::chrono::milliseconds timeout) {
    if (tls && tls->more())
        return true;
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
bool Client::Impl::drainSocket() {
    for (int reads = 0; reads < 64; ++reads) {
        constexpr std::size_t kChunk = 65536;
        char* into = reader->space(kChunk);
        const long n = readNow(into, kChunk);
        if (n > 0) {
            reader->commit(static_cast<std::size_t>(n));
            if (static_cast<std::size_t>(n) < kChunk)
                return true;
            continue;
        }
        return n == 0;
    }
    return true;
}

} // namespace handd::client
