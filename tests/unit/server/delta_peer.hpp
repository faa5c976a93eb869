// Test helper: a raw protobuf client of any minor that keeps the scene from the frames' object
// deltas and checks each frame's chain (docs/protocol.md, Object deltas).
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include "handd/v1/handd.pb.h"
#include "tests/unit/server/fd_messages.hpp"
#include "wire/endpoint.hpp"
#include "wire/framing.hpp"

namespace handd::testing {

// The scene a client keeps: replaced by a COMPLETE frame, updated by id by a CHANGED one
// whose objects_base_seq must be the seq of the frame received before it.
struct SceneReplica {
    std::vector<v1::ObjectFrame> objects;
    std::uint64_t last_seq = 0;
    int complete = 0, changed = 0;
    std::string error; // the first broken rule

    void apply(const v1::Frame& f) {
        if (f.objects_scope() == v1::OBJECTS_SCOPE_CHANGED) {
            ++changed;
            if (last_seq == 0 && error.empty())
                error = "frame " + std::to_string(f.seq()) + ": CHANGED as the first frame";
            if (f.objects_base_seq() != last_seq && error.empty())
                error = "frame " + std::to_string(f.seq()) + ": base " +
                        std::to_string(f.objects_base_seq()) + ", the frame before was " +
                        std::to_string(last_seq);
            for (const auto& o : f.objects()) {
                bool found = false;
                for (auto& mine : objects)
                    if (mine.id() == o.id()) {
                        mine = o;
                        found = true;
                    }
                if (!found && error.empty())
                    error = "frame " + std::to_string(f.seq()) + ": unknown id " +
                            std::to_string(o.id());
            }
        } else {
            ++complete;
            objects.assign(f.objects().begin(), f.objects().end());
        }
        last_seq = f.seq();
    }
};

// Every object, every field, in order: "" when equal.
inline std::string sceneDifference(const std::vector<v1::ObjectFrame>& got,
                                   const std::vector<v1::ObjectFrame>& want) {
    if (got.size() != want.size())
        return std::to_string(got.size()) + " objects, want " + std::to_string(want.size());
    for (std::size_t i = 0; i < got.size(); ++i)
        if (got[i].SerializeAsString() != want[i].SerializeAsString())
            return "object " + std::to_string(i) + ": " + got[i].ShortDebugString() + ", want " +
                   want[i].ShortDebugString();
    return {};
}

class DeltaPeer {
public:
    struct Options {
        std::uint32_t minor = 8;
        v1::Delivery delivery = v1::DELIVERY_EVERY_FRAME;
        double max_rate_hz = 0;
        std::uint32_t decimation = 1;
        bool objects_only = false;
    };

    DeltaPeer(const std::string& endpoint, const Options& o)
        : reader_(64 << 20) {
        const auto ep = wire::Endpoint::parse(endpoint);
        fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
        // A small window, so that a peer that stops reading makes the server queue soon.
        const int window = 64 * 1024;
        ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &window, sizeof(window));
        sockaddr_in sa{};
        sa.sin_family = AF_INET;
        sa.sin_port = htons(ep.port);
        sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&sa), sizeof(sa)) == 0;
        v1::ClientMessage m;
        auto& hello = *m.mutable_hello();
        hello.set_protocol_major(1);
        hello.set_protocol_minor(o.minor);
        hello.set_client_name("delta-peer");
        auto& sub = *hello.mutable_subscription();
        sub.set_delivery(o.delivery);
        sub.set_max_rate_hz(o.max_rate_hz);
        sub.set_decimation(o.decimation);
        if (o.objects_only)
            sub.add_contents(v1::CONTENT_OBJECTS);
        send(m);
    }
    ~DeltaPeer() { ::close(fd_); }
    DeltaPeer(const DeltaPeer&) = delete;
    DeltaPeer& operator=(const DeltaPeer&) = delete;

    bool connected() const { return connected_; }
    void sceneRequest() {
        v1::ClientMessage m;
        m.mutable_scene_request();
        send(m);
    }
    // The next frame within `timeout` (applied to `scene`); events are counted, replies skipped.
    std::optional<v1::Frame> frame(std::chrono::milliseconds timeout) {
        const auto until = std::chrono::steady_clock::now() + timeout;
        v1::ServerMessage m;
        while (next(m, until)) {
            if (m.has_event() && m.event().has_frames_dropped())
                dropped += m.event().frames_dropped().count();
            if (m.has_goodbye())
                goodbye = true;
            if (m.has_frame()) {
                scene.apply(m.frame());
                // Moved, not copied: a copy of every frame was a third of a 1 kHz reader's CPU
                // under ASan, which a loaded host may not give it.
                return std::move(*m.mutable_frame());
            }
        }
        return std::nullopt;
    }

    SceneReplica scene;
    std::uint64_t dropped = 0;
    bool goodbye = false;

private:
    void send(const v1::ClientMessage& m) {
        const auto bytes = wire::encodeDelimited(m);
        ::send(fd_, bytes->data(), bytes->size(), MSG_NOSIGNAL);
    }
    bool next(v1::ServerMessage& out, std::chrono::steady_clock::time_point until) {
        return nextServerMessage(fd_, reader_, out, until);
    }

    int fd_ = -1;
    bool connected_ = false;
    wire::DelimitedReader reader_;
};

} // namespace handd::testing
