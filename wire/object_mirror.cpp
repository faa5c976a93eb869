// ObjectMirror: frames' objects applied by id, written out as Frame.objects fields.
#include "wire/object_mirror.hpp"

#include <algorithm>
#include <cassert>
#include <utility>

#include "wire/framing.hpp"

namespace handd::wire {

void ObjectMirror::set(std::size_t index, const v1::ObjectFrame& object, std::uint64_t seq) {
    Entry& e = entries_[index];
    e.id = object.id();
    e.changed_seq = seq;
    e.held = nullptr;
    e.body.clear();
    object.AppendToString(&e.body); // keeps the string's storage: no allocation once warm
}

void ObjectMirror::replaceScene(const v1::Frame& frame, bool hold) {
    const auto& objects = frame.objects();
    const std::uint64_t seq = frame.seq();
    scene_seq_ = seq;
    const auto n = static_cast<std::size_t>(objects.size());
    entries_.resize(n);
    by_id_.resize(n);
    bool sorted = true;
    for (std::size_t i = 0; i < n; ++i) {
        const v1::ObjectFrame& o = objects[static_cast<int>(i)];
        if (hold) {
            Entry& e = entries_[i];
            e.id = o.id();
            e.changed_seq = seq;
            e.held = &o;
        } else {
            set(i, o, seq);
        }
        by_id_[i] = {entries_[i].id, i};
        sorted = sorted && (i == 0 || by_id_[i - 1] < by_id_[i]);
    }
    if (!sorted) // a scene's ids mostly come in order: no sort for them
        std::sort(by_id_.begin(), by_id_.end());
}

void ObjectMirror::applyChanges(const v1::Frame& frame) {
    for (const v1::ObjectFrame& o : frame.objects()) {
        const auto it =
            std::lower_bound(by_id_.begin(), by_id_.end(), std::pair<int, std::size_t>{o.id(), 0});
        if (it == by_id_.end() || it->first != o.id()) {
            ++unknown_ids_;
            continue;
        }
        set(it->second, o, frame.seq());
    }
}

void ObjectMirror::update(const v1::Frame& frame, const std::shared_ptr<const v1::Frame>& hold) {
    seq_ = frame.seq();
    if (frame.objects_scope() != v1::OBJECTS_SCOPE_CHANGED) {
        // The frame held before is let go once no entry points into it.
        const std::shared_ptr<const v1::Frame> before = std::exchange(held_, hold);
        replaceScene(frame, hold != nullptr);
        return;
    }
    applyChanges(frame);
}

void ObjectMirror::apply(const v1::Frame& frame) {
    update(frame, nullptr);
}

void ObjectMirror::applyHeld(const std::shared_ptr<const v1::Frame>& frame) {
    update(*frame, frame);
}

void ObjectMirror::take(std::size_t i, const Entry& e) {
    Entry& mine = entries_[i];
    mine.id = e.id;
    mine.changed_seq = e.changed_seq;
    mine.held = e.held;
    if (e.held == nullptr)
        mine.body = e.body;
}

void ObjectMirror::catchUp(const ObjectMirror& newer) {
    if (newer.scene_seq_ > seq_ || newer.entries_.size() != entries_.size()) {
        // The held entries are shared with `newer`, with the frame they point into.
        const std::shared_ptr<const v1::Frame> before = std::exchange(held_, newer.held_);
        entries_.resize(newer.entries_.size());
        for (std::size_t i = 0; i < entries_.size(); ++i)
            take(i, newer.entries_[i]);
        by_id_ = newer.by_id_;
    } else {
        // The scene the same since seq_: its held entries changed at its replacement, at or
        // before seq_, so only encoded ones are taken.
        for (std::size_t i = 0; i < entries_.size(); ++i) {
            const Entry& e = newer.entries_[i];
            if (e.changed_seq > seq_) {
                assert(e.held == nullptr);
                take(i, e);
            }
        }
    }
    seq_ = newer.seq_;
    scene_seq_ = newer.scene_seq_;
    unknown_ids_ = newer.unknown_ids_;
}

void ObjectMirror::encodeHeld() {
    if (!held_)
        return;
    for (std::size_t i = 0; i < entries_.size(); ++i)
        if (entries_[i].held != nullptr)
            set(i, *entries_[i].held, entries_[i].changed_seq);
    held_.reset();
}

std::size_t ObjectMirror::bodySize(const Entry& e) {
    return e.held != nullptr ? e.held->ByteSizeLong() : e.body.size();
}

std::size_t ObjectMirror::appendObjects(std::uint64_t base, std::string& out) const {
    std::size_t n = 0;
    for (const Entry& e : entries_) {
        if (base != 0 && e.changed_seq <= base)
            continue;
        out.push_back(kObjectsTag);
        appendVarint(bodySize(e), out);
        if (e.held != nullptr)
            e.held->AppendToString(&out);
        else
            out += e.body;
        ++n;
    }
    return n;
}

std::size_t ObjectMirror::objectsBytes(std::uint64_t base) const {
    std::size_t bytes = 0;
    for (const Entry& e : entries_) {
        if (base == 0 || e.changed_seq > base) {
            const std::size_t size = bodySize(e);
            bytes += 1 + varintSize(size) + size;
        }
    }
    return bytes;
}

bool ObjectMirror::object(std::size_t i, v1::ObjectFrame& out) const {
    if (i >= entries_.size())
        return false;
    if (entries_[i].held != nullptr) {
        out.CopyFrom(*entries_[i].held);
        return true;
    }
    return out.ParseFromString(entries_[i].body);
}

} // namespace handd::wire
