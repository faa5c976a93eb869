// handd_floor's clients: accept, read the Hello, and one send() of each tick's frame to each.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tests/bench/floor/args.hpp"
#include "wire/framing.hpp"

namespace handd::floor {

class Fanout {
public:
    explicit Fanout(const Args& args); // binds; throws std::runtime_error naming the endpoint
    ~Fanout();
    Fanout(const Fanout&) = delete;
    Fanout& operator=(const Fanout&) = delete;

    // Registers the listeners and clients with `epoll_fd`; events carry a pointer to this.
    void watch(int epoll_fd);
    // A listener or client socket is readable: accept, or read (a Hello; EOF closes).
    void onReadable(int epoll_fd, int fd);
    // The tick's frame to every client whose Hello came and whose rate says it is due.
    void send(std::uint64_t seq, std::int64_t tick_ns);

    std::uint64_t framesSent() const { return sent_; }
    std::uint64_t framesSkipped() const { return skipped_; } // socket full: not written

private:
    struct Client {
        int fd = -1;
        wire::DelimitedReader reader{64 * 1024};
        bool subscribed = false;
        std::int64_t interval_ns = 0; // 0: every tick
        std::int64_t next_due_ns = 0; // 0: the first frame is due
        std::int64_t phase_ns = 0;
        std::string rest; // the part of a frame a full socket did not take
    };
    void accept(int epoll_fd, int listener);
    void read(Client& c);
    void close(std::size_t index);
    const std::string& encode(std::uint64_t seq, std::int64_t tick_ns);

    Args args_;
    std::vector<int> listeners_;
    std::vector<std::unique_ptr<Client>> clients_;
    std::string frame_;
    std::uint64_t sent_ = 0, skipped_ = 0, ids_ = 0;
};

} // namespace handd::floor
