// Live sessions and the fan-out to them.
#include "daemon/server/session_manager.hpp"

#include <algorithm>
#include <array>

namespace handd::server {

SessionManager::SessionManager() {
    ended_.reserve(16);
}

void SessionManager::add(std::shared_ptr<Session> session) {
    sessions_.push_back(std::move(session));
    ++live_;
}

bool SessionManager::remove(const Session& session) {
    auto it = std::find_if(sessions_.begin(), sessions_.end(),
                           [&](const auto& s) { return s.get() == &session; });
    if (it == sessions_.end())
        return false;
    --live_;
    if (passes_ > 0) {
        // Mid-pass: the slot empties, the pass goes on over the others, and the session is
        // destroyed only after it (its own call may be on the stack).
        ended_.push_back(std::move(*it));
        return true;
    }
    std::swap(*it, sessions_.back());
    sessions_.pop_back();
    return true;
}

template <typename F> void SessionManager::forEach(F&& f) {
    ++passes_;
    // By index: a session added meanwhile (none are, from a delivery) would be seen too.
    for (std::size_t i = 0; i < sessions_.size(); ++i)
        if (Session* s = sessions_[i].get())
            f(*s);
    if (--passes_ == 0 && !ended_.empty())
        compact();
}

void SessionManager::compact() {
    std::erase(sessions_, nullptr);
    ended_.clear();
}

std::size_t SessionManager::fanOutFrame(const std::shared_ptr<const v1::Frame>& frame,
                                        std::uint64_t publication, FrameEncodings& encodings,
                                        const wire::ObjectMirror& objects, SendBatch* batch) {
    // Contents masks have 6 bits: a table indexed by mask keeps this tick's encodings at
    // hand, so the shared ones are looked up once per mask.
    std::array<wire::SharedBytes, 64> by_mask{};
    std::size_t given = 0;
    forEach([&](Session& s) {
        if (s.offerFrame(frame) != Session::Offer::Write)
            return;
        const ContentMask mask = s.subscription().contents & 63u;
        const Session::FrameNeed need = s.frameNeed(*frame);
        if (need.objects) {
            s.deliverFrame(frame->seq(),
                           encodings.getObjects(publication, *frame, mask, objects, need.base),
                           batch);
            ++given;
            return;
        }
        auto& bytes = by_mask[mask];
        if (!bytes)
            bytes = encodings.get(publication, *frame, mask);
        s.deliverFrame(frame->seq(), bytes, batch);
        ++given;
    });
    if (batch)
        batch->flush();
    return given;
}

void SessionManager::fanOut(const wire::SharedBytes& message) {
    forEach([&](Session& s) {
        if (s.wantsEvents())
            s.deliverEvent(message);
    });
}

void SessionManager::goodbyeAllAfterQueued(v1::GoodbyeReason reason, const std::string& text,
                                           DisconnectReason why) {
    forEach([&](Session& s) { s.goodbyeAfterQueued(reason, text, why); });
}

SessionManager::Speaking SessionManager::speaking() const {
    Speaking out;
    for (const auto& s : sessions_)
        if (s) {
            out.open += s->closed() ? 0 : 1;
            if (!s->doneSpeaking()) {
                ++out.sessions;
                out.frames_queued += s->framesQueued();
            }
        }
    return out;
}

void SessionManager::closeAll(DisconnectReason why) {
    forEach([&](Session& s) { s.close(why); });
}

SessionManager::Wants SessionManager::wants() const {
    Wants w;
    for (const auto& s : sessions_)
        if (s) {
            w.earliest = std::min(w.earliest, s->wantsFrameAt());
            w.every_frame = w.every_frame || s->wantsEveryFrame();
        }
    return w;
}

void SessionManager::lookAgainAll() {
    forEach([](Session& s) { s.lookAgain(); });
}

} // namespace handd::server
