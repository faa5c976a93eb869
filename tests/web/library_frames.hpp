// The client library's frames of the daemon that the web tests compare the gateway's with.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "handd/client.hpp"

namespace handd::testing {

// Reads `endpoint` with `options` on a thread of its own and keeps the last 5000 frames by
// seq, each as `keep` makes it. A timeout is no end: a loaded host's daemon may drop a reader
// that falls behind, which then connects again.
template <class T> class LibraryFrames {
public:
    LibraryFrames(const std::string& endpoint, const client::Options& options,
                  std::function<T(const v1::Frame&)> keep)
        : keep_(std::move(keep)) {
        client.connect(endpoint, options);
        reader_ = std::thread([this] { read(); });
    }
    ~LibraryFrames() { stop(); }
    LibraryFrames(const LibraryFrames&) = delete;
    LibraryFrames& operator=(const LibraryFrames&) = delete;

    void stop() {
        stop_ = true;
        if (reader_.joinable())
            reader_.join();
    }
    // Waits up to 20 s for a frame of `seq` or later: the library's EVERY_FRAME stream may lag
    // behind the gateway's newest frames on a loaded host.
    void waitFor(std::uint64_t seq) {
        for (int i = 0; i < 400; ++i) {
            {
                std::lock_guard lock(mutex);
                if (!frames.empty() && frames.rbegin()->first >= seq)
                    return;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
    }

    client::Client client;
    std::mutex mutex; // guards frames
    std::map<std::uint64_t, T> frames;

private:
    void read() {
        v1::ServerMessage m;
        while (!stop_) {
            if (!client.connected()) {
                try {
                    client.reconnect();
                } catch (const std::exception&) {
                    std::this_thread::sleep_for(std::chrono::milliseconds(100));
                    continue;
                }
            }
            if (client.next(m, std::chrono::milliseconds(100)) && m.has_frame()) {
                T kept = keep_(m.frame());
                std::lock_guard lock(mutex);
                frames[m.frame().seq()] = std::move(kept);
                if (frames.size() > 5000)
                    frames.erase(frames.begin());
            }
        }
    }

    std::function<T(const v1::Frame&)> keep_;
    std::atomic<bool> stop_{false};
    std::thread reader_;
};

} // namespace handd::testing
