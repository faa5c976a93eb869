// A shard: its io thread, its sessions' arrival and end, the hand-off ring, the drain.
#include "daemon/server/shard.hpp"

#include <cstring>
#include <shared_mutex>
#include <string>
#include <utility>

#include "daemon/log/log.hpp"
#include "os/clock.hpp"
#include "os/thread_priority.hpp"

namespace handd::server {

namespace {

// Refused (no CAP_SYS_NICE) the io threads run at normal priority; the first one says so.
void raiseIoPriority(int priority, int index) {
    const int err = os::raiseThreadToFifo(priority);
    if (index != 0 || priority <= 0)
        return;
    if (err != 0)
        log::server().warn("io threads: SCHED_FIFO priority {} refused ({}); frames to local "
                           "clients may wait for a scheduler slice under load",
                           priority, std::strerror(err));
    else
        log::server().info("io threads: SCHED_FIFO priority {}", priority);
}

} // namespace

Shard::Shard(ServerState& state, int index)
    : SessionContext(state)
    , index_(index)
    , batch_(state.config.io_uring)
    , pending_(kMaxPendingFrames) {
    draining_.reserve(kDrainStep);
}

std::uint64_t Shard::streamFrom() {
    std::lock_guard lock(pending_mutex_);
    wake_at_ = 0;
    return published_seq_;
}

void Shard::wakeForFrames() {
    std::lock_guard lock(pending_mutex_);
    wake_at_ = 0;
}

// After a pass over the sessions (the io thread): from which tick on a frame wakes it.
void Shard::updateWakeAt() {
    const auto wants = sessions_.wants();
    groups_rates_ = !wants.every_frame;
    std::lock_guard lock(pending_mutex_);
    wake_at_ = wants.earliest;
}

void Shard::sessionEnded(Session& session, DisconnectReason reason) {
    log::server().info(
        "client {} ({}) disconnected: {}{}{}", session.id(), session.peer(), reasonName(reason),
        session.conflated() > 0 ? ", " + std::to_string(session.conflated()) + " frames conflated"
                                : std::string(),
        session.linkQueued() > 0
            ? ", its link seen to queue " + std::to_string(session.linkQueued()) + " times"
            : std::string());
    state().countDisconnect(reason);
    if (sessions_.remove(session))
        --state().counters.clients;
    if (session.admitted())
        state().admission.release(session.peerKey());
    if (session.refusing())
        state().admission.endRefusal();
}

void Shard::adopt(std::shared_ptr<Session> session, std::optional<std::string> refusal) {
    sessions_.add(session);
    ++state().counters.clients;
    log::server().info("client {} connected from {}", session->id(), session->peer());
    if (refusal)
        return session->refuse(std::move(*refusal));
    session->start();
}

void Shard::goodbyeAll() {
    for (bool more = true; more;) {
        drain();
        std::lock_guard lock(pending_mutex_);
        more = pending_count_ > 0 || !messages_.empty();
    }
    sessions_.goodbyeAllAfterQueued(v1::GOODBYE_REASON_SHUTDOWN, "daemon stopping",
                                    DisconnectReason::Shutdown);
}

void Shard::closeAll() {
    sessions_.closeAll(DisconnectReason::Shutdown);
}

void Shard::publish(const std::shared_ptr<const v1::Frame>& frame, std::uint64_t publication) {
    bool post = false;
    {
        std::lock_guard lock(pending_mutex_);
        published_seq_ = frame->seq();
        if (!drain_posted_ && frame->tick_monotonic_ns() < wake_at_) {
            // Wanted by none: what waits in the ring is only the frames skipped before.
            while (pending_count_ > 0) {
                takeOldest();
                objects_behind_ = true;
            }
            pending_[pending_head_] = Pending{frame, publication, nullptr};
            pending_count_ = 1;
            state().counters.frames_skipped.fetch_add(1, std::memory_order_relaxed);
            return;
        }
        if (pending_count_ == kMaxPendingFrames) {
            takeOldest(); // released here, outside the loop's hot data
            ++handoff_lost_;
            objects_behind_ = true;
        }
        pending_[(pending_head_ + pending_count_) % kMaxPendingFrames] =
            Pending{frame, publication, nullptr};
        ++pending_count_;
        post = !drain_posted_;
        drain_posted_ = true;
    }
    if (post)
        asio::post(io, [this] { drain(); });
}

void Shard::publishMessage(wire::SharedBytes bytes) {
    bool post = false;
    {
        std::lock_guard lock(pending_mutex_);
        messages_.push_back({frames_in_ + pending_count_, std::move(bytes)});
        post = !drain_posted_;
        drain_posted_ = true;
    }
    if (post)
        asio::post(io, [this] { drain(); });
}

void Shard::run() {
    sweep_timer_.expires_after(LatestFrame::kRetry);
    sweep_timer_.async_wait([this](std::error_code ec) {
        if (!ec)
            sweep();
    });
    thread_ = std::thread([this] {
        os::nameThread("handd-io" + std::to_string(index_));
        raiseIoPriority(state().config.io_realtime_priority, index_);
        try {
            io.run();
        } catch (const std::exception& e) {
            log::server().critical("io thread stopped: {}", e.what());
        }
    });
}

void Shard::finish() {
    sweep_timer_.cancel();
    work_.reset();
    io.stop();
}

void Shard::join() {
    if (thread_.joinable())
        thread_.join();
}

void Shard::sweep() {
    drain(); // the frame skipped last, if any: the newest there is
    sessions_.lookAgainAll();
    updateWakeAt();
    sweep_timer_.expires_at(sweep_timer_.expiry() + LatestFrame::kRetry);
    sweep_timer_.async_wait([this](std::error_code ec) {
        if (!ec)
            sweep();
    });
}

// The ring's oldest frame, its slot emptied. Under pending_mutex_.
Shard::Pending Shard::takeOldest() {
    Pending p = std::move(pending_[pending_head_]);
    pending_head_ = (pending_head_ + 1) % kMaxPendingFrames;
    --pending_count_;
    ++frames_in_;
    return p;
}

// A frame the io thread never took was let go: its objects are not in objects_. Only the
// newest frame of the ring stays, and objects_ becomes the server's newest objects, which are
// at that frame while the caller holds their mutex (the objects changed since objects_'s
// frame are copied, the whole scene if it was replaced). The frames let go here are lost to every
// session as the skipped ones were: an EVERY_FRAME session sees the gap, the next frame of any
// session lists the objects changed since its last. Under the newest objects' mutex, then
// pending_mutex_.
void Shard::catchUpObjects() {
    while (pending_count_ > 1)
        takeOldest();
    objects_.catchUp(state().newest.objects);
    objects_behind_ = false;
    state().counters.object_resyncs.fetch_add(1, std::memory_order_relaxed);
}

// Up to kDrainStep frames and events, in the order published, then again (posted) while
// any wait.
void Shard::drain() {
    std::uint64_t lost = 0;
    {
        // A catch-up reads the newest objects, whose mutex comes first. Only this thread
        // clears objects_behind_, so it is still set once both are held.
        std::shared_lock<std::shared_mutex> newest;
        std::unique_lock lock(pending_mutex_);
        if (objects_behind_) {
            lock.unlock();
            newest = std::shared_lock(state().newest.mutex);
            lock.lock();
            catchUpObjects();
        }
        lost = std::exchange(handoff_lost_, 0);
        while (draining_.size() < kDrainStep) {
            if (!messages_.empty() && messages_.front().after_frames <= frames_in_) {
                draining_.push_back(Pending{nullptr, 0, std::move(messages_.front().bytes)});
                messages_.pop_front();
            } else if (pending_count_ > 0) {
                draining_.push_back(takeOldest());
            } else {
                break;
            }
        }
    }
    // A scene taken from the newest objects is encoded here, outside both locks: on neither
    // the loop nor its wait for the newest objects' lock.
    objects_.encodeHeld();
    if (lost > 0)
        log::server().warn("io thread {} frames behind: {} frames dropped for every session "
                           "(each EVERY_FRAME client is told)",
                           kMaxPendingFrames, lost);
    for (const auto& p : draining_) {
        if (!p.frame) {
            sessions_.fanOut(p.message);
            continue;
        }
        objects_.apply(*p.frame);
        if (sessions_.fanOutFrame(p.frame, p.publication, state().encodings, objects_, &batch_) > 0)
            write_timing_.record(p.frame->tick_monotonic_ns(), os::monotonicNs());
    }
    if (batch_.backend() != SendBatch::Backend::IoUring)
        state().counters.io_uring_writes = false; // the ring failed in use; the batch said why
    draining_.clear();
    const auto wants = sessions_.wants();
    groups_rates_ = !wants.every_frame;
    bool more = false;
    {
        std::lock_guard lock(pending_mutex_);
        wake_at_ = wants.earliest;
        more = pending_count_ > 0 || !messages_.empty();
        drain_posted_ = more;
    }
    if (more)
        asio::post(io, [this] { drain(); });
}

} // namespace handd::server
