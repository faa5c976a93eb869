// The Welcome builds' thread: a queue per peer, taken in turn, gone sessions' jobs dropped.
#include "daemon/server/welcome_queue.hpp"

#include <algorithm>
#include <exception>

#include "daemon/log/log.hpp"
#include "os/thread_priority.hpp"

namespace handd::server {

WelcomeQueue::WelcomeQueue()
    : thread_([this] {
        os::nameThread("handd-welcome");
        run();
    }) {}

WelcomeQueue::~WelcomeQueue() {
    stop();
}

void WelcomeQueue::stop() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable() && thread_.get_id() != std::this_thread::get_id())
        thread_.join();
    std::lock_guard lock(mutex_);
    queues_.clear();
    turns_.clear();
    waiting_ = 0;
}

// A peer that keeps connecting and leaving would otherwise keep a job (and its session's
// memory) per connection until its turn.
void WelcomeQueue::dropGone(std::deque<Job>& queue) {
    const auto before = queue.size();
    std::erase_if(queue, [](const Job& j) { return j.gone(); });
    skipped_ += before - queue.size();
    waiting_ -= before - queue.size();
}

void WelcomeQueue::submit(const std::string& peer, Job job) {
    {
        std::lock_guard lock(mutex_);
        if (stopping_)
            return;
        auto [it, fresh] = queues_.try_emplace(peer);
        dropGone(it->second);
        it->second.push_back(std::move(job));
        ++waiting_;
        if (fresh)
            turns_.push_back(peer);
    }
    wake_.notify_one();
}

void WelcomeQueue::run() {
    std::unique_lock lock(mutex_);
    while (true) {
        wake_.wait(lock, [this] { return stopping_ || !turns_.empty(); });
        if (stopping_)
            return;
        const std::string peer = std::move(turns_.front());
        turns_.pop_front();
        auto it = queues_.find(peer);
        dropGone(it->second);
        if (it->second.empty()) {
            queues_.erase(it);
            continue;
        }
        Job job = std::move(it->second.front());
        it->second.pop_front();
        --waiting_;
        if (it->second.empty())
            queues_.erase(it);
        else
            turns_.push_back(peer); // its next build after every other peer's
        lock.unlock();
        try {
            job.build();
        } catch (const std::exception& e) {
            log::server().error("Welcome build failed: {}", e.what());
        }
        job = {}; // its session let go outside the lock
        lock.lock();
        ++built_;
    }
}

std::size_t WelcomeQueue::waiting() const {
    std::lock_guard lock(mutex_);
    return waiting_;
}

std::uint64_t WelcomeQueue::skipped() const {
    std::lock_guard lock(mutex_);
    return skipped_;
}

std::uint64_t WelcomeQueue::built() const {
    std::lock_guard lock(mutex_);
    return built_;
}

} // namespace handd::server
