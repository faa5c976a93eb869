// The object table kept from COMPLETE and CHANGED frames.
#include "handd/scene.hpp"

#include <algorithm>

#include "clients/lib/object_copy.hpp"

namespace handd::client {

namespace {

// `to` becomes `from`, reusing the ObjectFrames `to` has (and their sub-messages). `plain`:
// `from` has no fields unknown to this build.
void copyObjects(const google::protobuf::RepeatedPtrField<v1::ObjectFrame>& from,
                 google::protobuf::RepeatedPtrField<v1::ObjectFrame>& to, bool plain) {
    const int n = from.size();
    for (int i = 0; i < n; ++i) {
        v1::ObjectFrame& into = i < to.size() ? *to.Mutable(i) : *to.Add();
        if (plain)
            copyKnownObject(from.Get(i), into);
        else
            copyObject(from.Get(i), into);
    }
    while (to.size() > n)
        to.RemoveLast(); // kept for reuse
}

} // namespace

bool carriesObjects(const v1::Subscription& subscription) {
    const auto& c = subscription.contents();
    return !subscription.no_frames() &&
           (c.empty() || std::find(c.begin(), c.end(), v1::CONTENT_OBJECTS) != c.end());
}

KeptScene::Update KeptScene::apply(const v1::Frame& frame) {
    // Every object given, before anything may return.
    for (const auto& o : frame.objects())
        plain_ = plain_ && !hasUnknownFields(o);
    if (frame.objects_scope() != v1::OBJECTS_SCOPE_CHANGED) {
        // COMPLETE, or a daemon before minor 8 (UNSPECIFIED), or a scope newer than this
        // library: every object. Read as the whole scene, which a newer scope would have to
        // be to stay readable by clients that treat unknown enum values as unspecified.
        copyObjects(frame.objects(), objects_, plain_);
        index_.clear();
        index_.reserve(static_cast<std::size_t>(objects_.size()));
        for (int i = 0; i < objects_.size(); ++i)
            index_.emplace(objects_.Get(i).id(), i); // ids are unique in a scene
        seq_ = frame.seq();
        current_ = true;
        return Update::Replaced;
    }
    if (!current_)
        return Update::Waiting;
    if (frame.objects_base_seq() != seq_) {
        current_ = false;
        return Update::Lost;
    }
    // All or nothing: a frame naming an object the table lacks applies none of its changes.
    for (const auto& o : frame.objects())
        if (index_.find(o.id()) == index_.end()) {
            current_ = false;
            return Update::Lost;
        }
    for (const auto& o : frame.objects())
        copyObject(o, *objects_.Mutable(index_.find(o.id())->second));
    seq_ = frame.seq();
    return Update::Applied;
}

void KeptScene::clear() {
    objects_.Clear();
    plain_ = true;
    index_.clear();
    seq_ = 0;
    current_ = false;
}

const v1::ObjectFrame* KeptScene::find(std::int32_t id) const {
    const auto it = index_.find(id);
    return it == index_.end() ? nullptr : &objects_.Get(it->second);
}

KeptScene::Update KeptScene::applyAndFill(v1::Frame& frame) {
    const Update update = apply(frame);
    if (frame.objects_scope() == v1::OBJECTS_SCOPE_CHANGED && seq_ > 0)
        fill(frame);
    return update;
}

int KeptScene::indexOf(std::int32_t id) const {
    const auto it = index_.find(id);
    return it == index_.end() ? -1 : it->second;
}

void KeptScene::fill(v1::Frame& frame) const {
    copyObjects(objects_, *frame.mutable_objects(), plain_);
    if (current_) {
        frame.set_objects_scope(v1::OBJECTS_SCOPE_COMPLETE);
        frame.clear_objects_base_seq();
    }
}

} // namespace handd::client
