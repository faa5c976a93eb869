// Who handd-web lets in at accept: viewers' slots, handshakes apart, each peer's share.
#include "clients/web/core/admission.hpp"

#include <utility>

namespace handd::web {

Admission::Ticket::Ticket(Ticket&& other) noexcept
    : admission_(std::exchange(other.admission_, nullptr))
    , peer_(std::move(other.peer_))
    , handshake_(other.handshake_) {}

Admission::Ticket& Admission::Ticket::operator=(Ticket&& other) noexcept {
    if (this != &other) {
        release();
        admission_ = std::exchange(other.admission_, nullptr);
        peer_ = std::move(other.peer_);
        handshake_ = other.handshake_;
    }
    return *this;
}

Admission::Ticket::~Ticket() {
    release();
}

void Admission::Ticket::release() {
    if (admission_)
        std::exchange(admission_, nullptr)->release(peer_, handshake_);
}

bool Admission::Ticket::handshakeDone() {
    if (!admission_ || !handshake_)
        return admission_ != nullptr;
    Admission& a = *admission_;
    if (a.connections_ >= a.limits_.connections)
        return false;
    --a.handshakes_;
    ++a.connections_;
    --a.peers_[peer_].handshakes;
    handshake_ = false;
    return true;
}

Admission::Refusal Admission::roomFor(bool handshake) const {
    if (handshake)
        return handshakes_ >= limits_.handshakes ? Refusal::kHandshakes : Refusal::kNone;
    return connections_ >= limits_.connections ? Refusal::kConnections : Refusal::kNone;
}

Admission::Refusal Admission::admit(const std::string& peer, bool handshake, Ticket& ticket) {
    ticket = Ticket();
    if (const Refusal full = roomFor(handshake); full != Refusal::kNone)
        return full;
    const auto it = peers_.find(peer);
    if (it != peers_.end()) {
        if (it->second.connections >= limits_.per_peer)
            return Refusal::kPeer;
        if (handshake && it->second.handshakes >= limits_.handshakes_per_peer)
            return Refusal::kPeerHandshakes;
    }
    Use& use = it != peers_.end() ? it->second : peers_[peer];
    ++use.connections;
    if (handshake) {
        ++use.handshakes;
        ++handshakes_;
    } else {
        ++connections_;
    }
    ticket.admission_ = this;
    ticket.peer_ = peer;
    ticket.handshake_ = handshake;
    return Refusal::kNone;
}

void Admission::release(const std::string& peer, bool handshake) {
    const auto it = peers_.find(peer);
    if (it == peers_.end())
        return;
    --(handshake ? handshakes_ : connections_);
    if (handshake)
        --it->second.handshakes;
    if (--it->second.connections == 0)
        peers_.erase(it);
}

const char* Admission::reason(Refusal refusal) {
    switch (refusal) {
    case Refusal::kConnections:
        return "connection refused: at max_connections";
    case Refusal::kHandshakes:
        return "connection refused: at max_handshakes (TLS handshakes in progress)";
    case Refusal::kPeer:
        return "connection refused: too many connections from one peer";
    case Refusal::kPeerHandshakes:
        return "connection refused: too many TLS handshakes in progress from one peer";
    case Refusal::kNone:
        break;
    }
    return "";
}

std::size_t Admission::peerConnections(const std::string& peer) const {
    const auto it = peers_.find(peer);
    return it == peers_.end() ? 0 : it->second.connections;
}

std::size_t Admission::peerHandshakes(const std::string& peer) const {
    const auto it = peers_.find(peer);
    return it == peers_.end() ? 0 : it->second.handshakes;
}

} // namespace handd::web
