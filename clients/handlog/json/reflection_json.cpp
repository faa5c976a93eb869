// protobuf's reflection-based JSON printer with the options handlog has always used.
#include <google/protobuf/util/json_util.h>

#include "clients/handlog/json/frame_json.hpp"

namespace handd::handlog {

std::string reflectionJson(const google::protobuf::Message& message) {
    google::protobuf::util::JsonPrintOptions options;
    options.always_print_primitive_fields = true;
    options.add_whitespace = false;
    std::string out;
    const auto status = google::protobuf::util::MessageToJsonString(message, &out, options);
    if (!status.ok())
        return "{}";
    return out;
}

void appendJsonLine(const google::protobuf::Message& message, std::string& out) {
    // dynamic_cast, not the descriptor: a DynamicMessage of the same type is no v1::Frame.
    if (const auto* frame = dynamic_cast<const v1::Frame*>(&message);
        frame != nullptr && frameJsonMatchesSchema()) {
        appendFrameJson(*frame, out);
        return;
    }
    if (const auto* m = dynamic_cast<const v1::ServerMessage*>(&message);
        m != nullptr && m->has_event() && m->event().has_scene_changed() &&
        sceneChangedJsonMatchesSchema()) {
        appendSceneChangedJson(*m, out);
        return;
    }
    out += reflectionJson(message);
}

} // namespace handd::handlog
