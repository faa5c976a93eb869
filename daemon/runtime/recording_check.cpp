// A recording checked whole before it replays: every value it will feed the model in bounds.
#include "daemon/runtime/recording_check.hpp"

#include <cmath>

#include "config/parameters.hpp"
#include "daemon/runtime/model_record.hpp"
#include "messages/convert.hpp"
#include "model/bounds.hpp"

namespace handd::runtime {

using recording::RecordType;
namespace bounds = model::bounds;

namespace {

constexpr double kMaxChannel = 1e6; // raw glove readings, in magnitude
constexpr double kMaxTrackerPosition = bounds::kMaxPosition;

std::string paramsProblem(const model::Params& p) {
    for (const config::ParameterSpec& spec : config::parameters()) {
        if (spec.kind != config::ParameterKind::Number)
            continue;
        const double v = p.*(spec.field);
        if (!(v >= spec.min && v <= spec.max))
            return std::string(spec.name) + ": " + config::expectation(spec);
    }
    return {};
}

// A hand record's payload without its hand byte (10-15), or as it is (7-9).
bool handPayload(const recording::InputRecording::Step& step, int hand_count,
                 std::string_view& payload) {
    payload = step.payload;
    if (step.type != RecordType::HandGeometry && step.type != RecordType::HandCalibration &&
        step.type != RecordType::HandPlacement)
        return true;
    int hand = 0;
    return recording::decodeOfHand(step.payload, hand, payload) && hand < hand_count;
}

std::string stepProblem(const recording::InputRecording::Step& step, int hand_count) {
    std::string_view payload;
    if (!handPayload(step, hand_count, payload))
        return "malformed (no such hand)";
    switch (step.type) {
    case RecordType::Hand:
    case RecordType::HandGeometry: {
        model::HandGeometry hand;
        if (!decodeHand(payload, hand))
            return "malformed";
        return bounds::handProblem(hand);
    }
    case RecordType::Calibration:
    case RecordType::HandCalibration: {
        model::Calibration calibration;
        if (!decodeCalibration(payload, calibration))
            return "malformed";
        return bounds::calibrationProblem(calibration);
    }
    case RecordType::HandPlacement: {
        TrackerPlacement placement;
        return decodePlacement(payload, placement) ? std::string() : std::string("malformed");
    }
    case RecordType::Scene: {
        v1::Scene scene;
        if (!scene.ParseFromString(step.payload))
            return "malformed";
        if (scene.objects_size() > bounds::kMaxSceneObjects)
            return "object: expected at most " + std::to_string(bounds::kMaxSceneObjects) +
                   " objects";
        for (int i = 0; i < scene.objects_size(); ++i) {
            std::string error;
            if (!messages::objectFromProto(scene.objects(i), error))
                return "object[" + std::to_string(i) + "]: " + error;
        }
        return {};
    }
    case RecordType::Params: {
        v1::Params params;
        if (!params.ParseFromString(step.payload))
            return "malformed";
        return paramsProblem(messages::fromProto(params));
    }
    default:
        return {};
    }
}

const char* stepName(RecordType type) {
    switch (type) {
    case RecordType::Hand:
        return "hand";
    case RecordType::HandGeometry:
        return "hand 1's hand";
    case RecordType::Calibration:
        return "calibration";
    case RecordType::HandCalibration:
        return "hand 1's calibration";
    case RecordType::HandPlacement:
        return "hand 1's placement";
    case RecordType::Scene:
        return "scene";
    case RecordType::Params:
        return "params";
    default:
        return "record";
    }
}

std::string samplesProblem(const std::vector<recording::GloveSample>& gloves,
                           const std::vector<recording::TrackerSample>& trackers,
                           const std::string& whose) {
    for (std::size_t i = 0; i < gloves.size(); ++i)
        for (int c = 0; c < gloves[i].channel_count; ++c)
            if (!(std::abs(gloves[i].channels[static_cast<std::size_t>(c)]) <= kMaxChannel))
                return whose + "glove sample " + std::to_string(gloves[i].seq) + ": channel " +
                       std::to_string(c) + ": expected a finite reading within 1e6";
    for (const auto& t : trackers) {
        for (double v : t.position)
            if (!(std::abs(v) <= kMaxTrackerPosition))
                return whose + "tracker sample " + std::to_string(t.seq) +
                       ": position: expected finite coordinates within 100 m";
        double n = 0.0;
        for (double v : t.orientation)
            n += v * v;
        if (!(n > 1e-12 && n < 1e12))
            return whose + "tracker sample " + std::to_string(t.seq) +
                   ": orientation: expected a finite non-zero quaternion";
    }
    return {};
}

} // namespace

std::string recordingProblem(const recording::InputRecording& r) {
    const double hz = r.header.tick_rate_hz;
    if (!(hz >= 1.0 && hz <= 10000.0))
        return "header.tick_rate_hz: expected a tick rate in [1, 10000] Hz";
    std::size_t index = 0;
    for (const auto& step : r.steps) {
        ++index;
        if (step.type == RecordType::Tick) {
            if (!std::isfinite(step.tick.time_s))
                return "tick " + std::to_string(step.tick.tick) + ": time_s: expected finite";
            continue;
        }
        if (const std::string problem = stepProblem(step, r.header.handCount()); !problem.empty())
            return std::string(stepName(step.type)) + " record (step " + std::to_string(index) +
                   "): " + problem;
    }
    if (std::string problem = samplesProblem(r.gloves, r.trackers, ""); !problem.empty())
        return problem;
    return samplesProblem(r.gloves_1, r.trackers_1, "hand 1's ");
}

} // namespace handd::runtime
