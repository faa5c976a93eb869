// The Client's API: connection, the message stream, Control and Ping and their helpers.
#include <iterator>
#include <stdexcept>

#include "clients/lib/client_impl.hpp"

namespace handd::client {

using Clock = std::chrono::steady_clock;

v1::Subscription helloSubscription(const Options& options) {
    v1::Subscription s = options.subscription;
    if (latestDelivery(s) && !(s.max_rate_hz() > 0.0) && options.max_rate_hz > 0.0)
        s.set_max_rate_hz(options.max_rate_hz);
    if (latestDelivery(s) && options.pace_latest)
        s.set_paced(true);
    return s;
}

ControlRefused::ControlRefused(v1::ControlReply reply)
    : std::runtime_error(reply.message().empty() ? std::string("the daemon refused the control")
                                                 : reply.message())
    , reply_(std::move(reply)) {}

// Reads until `wanted` accepts a message or the timeout passes (then throws naming `what`,
// or the Goodbye received meanwhile). Frames read meanwhile are dropped: a caller waiting
// for a reply is not consuming the stream, and the next frame is newer. Every other message
// (events, replies to other requests) is kept for next(), ahead of what it has not read yet.
template <typename Wanted>
v1::ServerMessage Client::Impl::awaitReply(std::chrono::milliseconds timeout, Wanted wanted,
                                           const char* what) {
    const auto deadline = Clock::now() + timeout;
    std::deque<v1::ServerMessage> kept;
    v1::ServerMessage reply;
    for (;;) {
        auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
        if (left.count() <= 0 || !next(reply, left, nullptr)) {
            lookahead.insert(lookahead.begin(), std::make_move_iterator(kept.begin()),
                             std::make_move_iterator(kept.end()));
            if (goodbye)
                throw std::runtime_error("server said goodbye: " + goodbye->message());
            throw std::runtime_error(std::string("no ") + what + " within the timeout");
        }
        if (wanted(reply)) {
            lookahead.insert(lookahead.begin(), std::make_move_iterator(kept.begin()),
                             std::make_move_iterator(kept.end()));
            return reply;
        }
        if (!reply.has_frame())
            kept.push_back(std::move(reply));
    }
}

v1::ControlReply Client::Impl::control(v1::Control control, std::chrono::milliseconds timeout) {
    if (control.request_id() == 0)
        control.set_request_id(next_request++);
    if (control.auth_token().empty() && !options.auth_token.empty())
        control.set_auth_token(options.auth_token);
    v1::ClientMessage m;
    *m.mutable_control() = control;
    send(*wire::encodeDelimited(m));
    const auto id = control.request_id();
    return std::move(*awaitReply(
                          timeout,
                          [id](const v1::ServerMessage& r) {
                              return r.has_control_reply() && r.control_reply().request_id() == id;
                          },
                          "ControlReply")
                          .mutable_control_reply());
}

v1::ControlReply Client::Impl::command(v1::Control control) {
    v1::ControlReply reply = this->control(std::move(control), options.reply_timeout);
    if (!reply.ok())
        throw ControlRefused(std::move(reply));
    return reply;
}

v1::Pong Client::Impl::ping(std::int64_t client_time_ns, std::chrono::milliseconds timeout) {
    v1::ClientMessage m;
    m.mutable_ping()->set_client_time_ns(client_time_ns);
    send(*wire::encodeDelimited(m));
    return std::move(*awaitReply(
                          timeout,
                          [client_time_ns](const v1::ServerMessage& r) {
                              return r.has_pong() && r.pong().client_time_ns() == client_time_ns;
                          },
                          "Pong")
                          .mutable_pong());
}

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
    impl_->resetScene();
    impl_->open(parseEndpoint(impl_->endpoint));
    impl_->handshake();
}

void Client::close() {
    impl_->tls.reset();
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
    const bool kept = impl_->keepHandedFrame(out);
    if (!impl_->next(out, timeout, raw)) {
        if (kept)
            impl_->giveBackHandedFrame(out); // nothing read: `out` as it was
        return false;
    }
    if (out.has_frame())
        impl_->handOut(*out.mutable_frame());
    return true;
}

const KeptScene& Client::scene() const {
    return impl_->scene;
}

void Client::send(const v1::ClientMessage& message) {
    impl_->send(*wire::encodeDelimited(message));
}

v1::ControlReply Client::control(v1::Control control, std::chrono::milliseconds timeout) {
    return impl_->control(std::move(control), timeout);
}

v1::Pong Client::ping(std::chrono::milliseconds timeout) {
    return impl_->ping(Clock::now().time_since_epoch().count(), timeout);
}

ClockOffset Client::clockOffset(std::chrono::milliseconds timeout) {
    const std::int64_t sent = std::chrono::nanoseconds(Clock::now().time_since_epoch()).count();
    const v1::Pong pong = impl_->ping(sent, timeout);
    const std::int64_t received = std::chrono::nanoseconds(Clock::now().time_since_epoch()).count();
    return {pong.server().monotonic_ns() - (sent + (received - sent) / 2), received - sent};
}

v1::Status Client::status() {
    v1::Control c;
    c.mutable_status();
    return std::move(*impl_->command(std::move(c)).mutable_status());
}

v1::Status Client::setParameter(v1::Parameter parameter, double value,
                                std::optional<int> object_id) {
    v1::Control c;
    auto& set = *c.mutable_set_parameter();
    set.set_parameter(parameter);
    set.set_number(value);
    if (object_id)
        set.set_object_id(*object_id);
    return std::move(*impl_->command(std::move(c)).mutable_status());
}

namespace {

// The Control that sets a parameter whose value is an enum of its own.
template <typename Setter> v1::Control namedParameter(v1::Parameter parameter, Setter set) {
    v1::Control c;
    c.mutable_set_parameter()->set_parameter(parameter);
    set(*c.mutable_set_parameter());
    return c;
}

} // namespace

v1::Status Client::setParameter(v1::Mode mode) {
    auto c = namedParameter(v1::PARAMETER_MODE, [mode](auto& s) { s.set_mode(mode); });
    return std::move(*impl_->command(std::move(c)).mutable_status());
}

v1::Status Client::setParameter(v1::MomentWeighting weighting) {
    auto c = namedParameter(v1::PARAMETER_WEIGHTING,
                            [weighting](auto& s) { s.set_weighting(weighting); });
    return std::move(*impl_->command(std::move(c)).mutable_status());
}

v1::Status Client::setParameter(v1::MuOver mu_over) {
    auto c = namedParameter(v1::PARAMETER_MU_OVER, [mu_over](auto& s) { s.set_mu_over(mu_over); });
    return std::move(*impl_->command(std::move(c)).mutable_status());
}

v1::Status Client::setParameter(v1::Torsor torsor) {
    auto c = namedParameter(v1::PARAMETER_TORSOR, [torsor](auto& s) { s.set_torsor(torsor); });
    return std::move(*impl_->command(std::move(c)).mutable_status());
}

v1::Status Client::setParameter(v1::TrackerFilter filter) {
    auto c = namedParameter(v1::PARAMETER_TRACKER_FILTER,
                            [filter](auto& s) { s.set_tracker_filter(filter); });
    return std::move(*impl_->command(std::move(c)).mutable_status());
}

v1::Status Client::loadScene(const std::vector<v1::Object>& objects) {
    v1::Control c;
    for (const auto& o : objects)
        *c.mutable_load_scene()->add_objects() = o;
    c.mutable_load_scene(); // an empty scene is a scene too
    return std::move(*impl_->command(std::move(c)).mutable_status());
}

v1::Status Client::resetContacts() {
    v1::Control c;
    c.mutable_reset_contacts();
    return std::move(*impl_->command(std::move(c)).mutable_status());
}

v1::GloveCalibration Client::calibrate(v1::CalibrationPose pose, std::uint32_t hand) {
    v1::Control c;
    c.mutable_calibrate()->set_pose(pose);
    c.mutable_calibrate()->set_hand(hand);
    return std::move(*impl_->command(std::move(c)).mutable_calibration());
}

} // namespace handd::client
