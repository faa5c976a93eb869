// Scene loads prepared off the loop, and the token bucket that limits them.
#include "daemon/runtime/scene_load.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "messages/convert.hpp"
#include "messages/scene_event.hpp"
#include "model/bounds.hpp"

namespace handd::runtime {

PreparedScene prepareScene(std::vector<model::Object> objects, int hand_count) {
    PreparedScene out;
    out.objects = std::make_shared<const std::vector<model::Object>>(objects);
    // makeState sizes the state for the objects and the hands, and reads nothing else of the
    // model.
    model::Model hands;
    hands.hand_count = hand_count;
    out.state = model::makeState(hands, std::move(objects));
    out.result = model::makeResult(out.state);
    out.scene_bytes = messages::encodeScene(out.state.objects);
    return out;
}

std::optional<PreparedScene> prepareScene(const v1::LoadScene& load, std::string& error,
                                          int hand_count) {
    if (load.objects_size() > model::bounds::kMaxSceneObjects) {
        error =
            "scene has more than " + std::to_string(model::bounds::kMaxSceneObjects) + " objects";
        return std::nullopt;
    }
    std::vector<model::Object> objects;
    objects.reserve(static_cast<std::size_t>(load.objects_size()));
    std::set<int> ids;
    for (int i = 0; i < load.objects_size(); ++i) {
        std::string why;
        auto object = messages::objectFromProto(load.objects(i), why);
        if (!object) {
            error = "objects[" + std::to_string(i) + "]: " + why;
            return std::nullopt;
        }
        if (!ids.insert(object->id).second) {
            error = "objects[" + std::to_string(i) + "].id: " + std::to_string(object->id) +
                    " is used twice";
            return std::nullopt;
        }
        objects.push_back(*object);
    }
    return prepareScene(std::move(objects), hand_count);
}

SceneLoadLimit::SceneLoadLimit(double per_second, double burst)
    : per_second_(per_second)
    , burst_(burst)
    , tokens_(burst) {}

bool SceneLoadLimit::tryTake(std::int64_t now_ns, std::int64_t& retry_after_ns) {
    if (started_ && now_ns > last_ns_)
        tokens_ =
            std::min(burst_, tokens_ + static_cast<double>(now_ns - last_ns_) * 1e-9 * per_second_);
    if (!started_ || now_ns > last_ns_)
        last_ns_ = now_ns;
    started_ = true;
    if (tokens_ >= 1.0) {
        tokens_ -= 1.0;
        retry_after_ns = 0;
        return true;
    }
    retry_after_ns = static_cast<std::int64_t>(std::ceil((1.0 - tokens_) / per_second_ * 1e9));
    return false;
}

} // namespace handd::runtime
