// The Welcome builds: a thread of their own, one peer's after another's, a gone session's skipped.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>

namespace handd::server {

// A Welcome serialises the whole scene (up to 16,384 objects): on the controls' worker a flood
// of Hellos kept every Control waiting behind it, so the builds run here instead. Each peer
// (PeerKey::key) has its queue, and the thread takes one build of each peer in turn: a peer
// that floods waits for its own builds, the others get theirs after one build per peer. A job
// whose session has gone (closed before its turn) is dropped unbuilt, at its turn or when its
// peer queues another, so the builds waiting are at most the sessions still open (admission
// bounds them: max_clients, max_clients_per_peer). Thread-safe.
class WelcomeQueue {
public:
    struct Job {
        std::function<bool()> gone; // the session closed: nothing to build for
        std::function<void()> build;
    };

    WelcomeQueue();
    ~WelcomeQueue();
    WelcomeQueue(const WelcomeQueue&) = delete;
    WelcomeQueue& operator=(const WelcomeQueue&) = delete;

    void submit(const std::string& peer, Job job);
    // Ends the thread after the build running, if any; the jobs waiting are dropped.
    void stop();

    std::size_t waiting() const;   // jobs queued, gone ones not yet dropped included
    std::uint64_t skipped() const; // jobs dropped unbuilt, their session gone
    std::uint64_t built() const;

private:
    void run();
    void dropGone(std::deque<Job>& queue); // under mutex_

    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::map<std::string, std::deque<Job>> queues_; // a peer is here while it has jobs
    std::deque<std::string> turns_;                 // each peer of queues_ once
    std::size_t waiting_ = 0;
    std::uint64_t skipped_ = 0, built_ = 0;
    bool stopping_ = false;
    std::thread thread_;
};

} // namespace handd::server
