// The object table kept from COMPLETE and CHANGED frames.
#include "handd/scene.hpp"

#include <algorithm>

namespace handd::client {

bool carriesObjects(const v1::Subscription& subscription) {
    const auto& c = subscription.contents();
    return !subscription.no_frames() &&
           (c.empty() || std::find(c.begin(), c.end(), v1::CONTENT_OBJECTS) != c.end());
}

KeptScene::Update KeptScene::apply(const v1::Frame& frame) {
    if (frame.objects_scope() != v1::OBJECTS_SCOPE_CHANGED) {
        // COMPLETE, or a daemon before minor 8 (UNSPECIFIED), or a scope newer than this
        // library: every object. Read as the whole scene, which a newer scope would have to
        // be to stay readable by clients that treat unknown enum values as unspecified.
        objects_ = frame.objects();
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
        objects_.Mutable(index_.find(o.id())->second)->CopyFrom(o);
    seq_ = frame.seq();
    return Update::Applied;
}

void KeptScene::clear() {
    objects_.Clear();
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
    auto* out = frame.mutable_objects();
    const int n = objects_.size();
    for (int i = 0; i < n; ++i) {
        if (i < out->size())
            out->Mutable(i)->CopyFrom(objects_.Get(i));
        else
            out->Add()->CopyFrom(objects_.Get(i));
    }
    while (out->size() > n)
        out->RemoveLast(); // kept for reuse
    if (current_) {
        frame.set_objects_scope(v1::OBJECTS_SCOPE_COMPLETE);
        frame.clear_objects_base_seq();
    }
}

} // namespace handd::client
