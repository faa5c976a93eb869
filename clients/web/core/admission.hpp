// Who handd-web lets in at accept: the viewers' slots, the TLS handshakes in progress counted
// apart from them, and each peer's share of both, so that one peer's flood cannot starve
// another (docs/web.md, "Bounds").
#pragma once

#include <cstddef>
#include <string>
#include <unordered_map>

namespace handd::web {

struct AdmissionLimits {
    // Connections past their TLS handshake (every connection of a plain port): the viewers'.
    std::size_t connections = 4096;
    // TLS handshakes in progress, gateway-wide: they hold no viewer's slot.
    std::size_t handshakes = 256;
    // One peer's connections, in a handshake or past it.
    std::size_t per_peer = 64;
    // One peer's TLS handshakes in progress (a browser opens a handful at once).
    std::size_t handshakes_per_peer = 16;
};

class Admission {
public:
    enum class Refusal { kNone, kConnections, kHandshakes, kPeer, kPeerHandshakes };

    // A connection let in: counted until it is destroyed (or moved from). Movable, so that an
    // HTTP connection hands its place to the WebSocket it becomes.
    class Ticket {
    public:
        Ticket() = default;
        Ticket(Ticket&& other) noexcept;
        Ticket& operator=(Ticket&& other) noexcept;
        ~Ticket();
        Ticket(const Ticket&) = delete;
        Ticket& operator=(const Ticket&) = delete;

        // Its TLS handshake is done: it moves from the handshakes to the viewers' slots, or
        // false (still a handshake, to be closed) when those are all taken.
        bool handshakeDone();
        bool valid() const { return admission_ != nullptr; }
        bool inHandshake() const { return handshake_; }
        const std::string& peer() const { return peer_; }

    private:
        friend class Admission;
        void release();
        Admission* admission_ = nullptr;
        std::string peer_;
        bool handshake_ = false;
    };

    explicit Admission(const AdmissionLimits& limits)
        : limits_(limits) {}
    Admission(const Admission&) = delete;
    Admission& operator=(const Admission&) = delete;

    // Whether any connection could come in now, before the peer is known (a look-up).
    Refusal roomFor(bool handshake) const;
    // Lets a connection of `peer` in (`handshake`: it starts with a TLS handshake) into
    // `ticket`, or says which bound is full and leaves `ticket` empty.
    Refusal admit(const std::string& peer, bool handshake, Ticket& ticket);
    // "at max_connections", "too many connections from one peer", ...: a refusal's reason.
    static const char* reason(Refusal refusal);

    const AdmissionLimits& limits() const { return limits_; }
    std::size_t connections() const { return connections_; }
    std::size_t handshakes() const { return handshakes_; }
    // The peer's connections (handshakes included) and its handshakes in progress.
    std::size_t peerConnections(const std::string& peer) const;
    std::size_t peerHandshakes(const std::string& peer) const;
    std::size_t peers() const { return peers_.size(); }

private:
    struct Use {
        std::size_t connections = 0; // handshakes included
        std::size_t handshakes = 0;
    };
    void release(const std::string& peer, bool handshake);

    AdmissionLimits limits_;
    std::size_t connections_ = 0; // past the handshake
    std::size_t handshakes_ = 0;
    std::unordered_map<std::string, Use> peers_; // peers with a connection only
};

} // namespace handd::web
