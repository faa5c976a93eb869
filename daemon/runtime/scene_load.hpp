// Scene loads prepared off the loop (parsed, checked, built where the request arrives) and the
// rate the loop accepts them at.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "handd/v1/handd.pb.h"
#include "model/model.hpp"
#include "wire/framing.hpp"

namespace handd::runtime {

// A scene ready to swap in: the loop moves these into its own and allocates nothing.
struct PreparedScene {
    model::State state;
    model::TickResult result;
    // The objects as loaded, shared with the Welcome and status readers.
    std::shared_ptr<const std::vector<model::Object>> objects;
    // The state's objects as a serialised v1::Scene, for the SceneChanged event: some 135
    // bytes an object, made here so that the loop's share of a 16,384-object load is a copy.
    wire::SharedBytes scene_bytes;
};

// `hand_count`: the model's hands, each with its grasp memories of every object.
PreparedScene prepareScene(std::vector<model::Object> objects, int hand_count = 1);

// The objects of a LoadScene, checked against the model's bounds (count, ids used once, each
// object's shape and pose); nullopt with `error` saying which object and what.
std::optional<PreparedScene> prepareScene(const v1::LoadScene& load, std::string& error,
                                          int hand_count = 1);

// A token bucket: `burst` loads at once, then `per_second`. Scene loads are the one control
// whose cost grows with what the client sends, so they are the one that is limited. Not
// thread-safe: the caller serialises.
class SceneLoadLimit {
public:
    SceneLoadLimit(double per_second, double burst);
    // true: one load may go now. false: `retry_after_ns` says how long until one may.
    bool tryTake(std::int64_t now_ns, std::int64_t& retry_after_ns);
    double perSecond() const { return per_second_; }

private:
    double per_second_;
    double burst_;
    double tokens_;
    std::int64_t last_ns_ = 0;
    bool started_ = false;
};

// Accepted at most this often (sustained), and this many back to back.
inline constexpr double kSceneLoadsPerSecond = 10.0;
inline constexpr double kSceneLoadBurst = 4.0;

} // namespace handd::runtime
