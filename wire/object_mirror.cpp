// ObjectMirror: frames' objects applied by id, written out as Frame.objects fields.
#include "wire/object_mirror.hpp"

#include <algorithm>

#include "wire/framing.hpp"

namespace handd::wire {

void ObjectMirror::set(std::size_t index, const v1::ObjectFrame& object, std::uint64_t seq) {
    Entry& e = entries_[index];
    e.id = object.id();
    e.changed_seq = seq;
    e.body.clear();
    object.AppendToString(&e.body); // keeps the string's storage: no allocation once warm
}

void ObjectMirror::apply(const v1::Frame& frame) {
    const auto& objects = frame.objects();
    const std::uint64_t seq = frame.seq();
    seq_ = seq;
    if (frame.objects_scope() != v1::OBJECTS_SCOPE_CHANGED) {
        scene_seq_ = seq;
        const auto n = static_cast<std::size_t>(objects.size());
        entries_.resize(n);
        by_id_.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            set(i, objects[static_cast<int>(i)], seq);
            by_id_[i] = {entries_[i].id, i};
        }
        std::sort(by_id_.begin(), by_id_.end());
        return;
    }
    for (const v1::ObjectFrame& o : objects) {
        const auto it =
            std::lower_bound(by_id_.begin(), by_id_.end(), std::pair<int, std::size_t>{o.id(), 0});
        if (it == by_id_.end() || it->first != o.id()) {
            ++unknown_ids_;
            continue;
        }
        set(it->second, o, seq);
    }
}

void ObjectMirror::catchUp(const ObjectMirror& newer) {
    if (newer.scene_seq_ > seq_ || newer.entries_.size() != entries_.size()) {
        entries_ = newer.entries_;
        by_id_ = newer.by_id_;
    } else {
        for (std::size_t i = 0; i < entries_.size(); ++i)
            if (newer.entries_[i].changed_seq > seq_)
                entries_[i] = newer.entries_[i];
    }
    seq_ = newer.seq_;
    scene_seq_ = newer.scene_seq_;
    unknown_ids_ = newer.unknown_ids_;
}

std::size_t ObjectMirror::appendObjects(std::uint64_t base, std::string& out) const {
    std::size_t n = 0;
    for (const Entry& e : entries_) {
        if (base != 0 && e.changed_seq <= base)
            continue;
        out.push_back(kObjectsTag);
        appendVarint(e.body.size(), out);
        out += e.body;
        ++n;
    }
    return n;
}

std::size_t ObjectMirror::objectsBytes(std::uint64_t base) const {
    std::size_t bytes = 0;
    for (const Entry& e : entries_)
        if (base == 0 || e.changed_seq > base)
            bytes += 1 + varintSize(e.body.size()) + e.body.size();
    return bytes;
}

bool ObjectMirror::object(std::size_t i, v1::ObjectFrame& out) const {
    return i < entries_.size() && out.ParseFromString(entries_[i].body);
}

} // namespace handd::wire
