// handlog's JSON lines: hand-written emitters for Frame and SceneChanged, reflection for the rest.
#pragma once

#include <string>

#include "handd/v1/handd.pb.h"

namespace handd::handlog {

// Appends `frame` exactly as reflectionJson() prints it (protobuf's canonical JSON, default
// values included, no whitespace), some ten times faster. Only valid while
// frameJsonMatchesSchema(): the emitter knows the Frame of the .proto it was written for.
void appendFrameJson(const v1::Frame& frame, std::string& out);

// true when every message a Frame contains has exactly the fields, numbers, JSON names and
// types the emitter was written for; else `why` names the first difference. A minor
// version that adds a field makes this false, and jsonLine() falls back to reflection.
bool frameJsonMatchesSchema(std::string* why = nullptr);

// Appends a ServerMessage that holds a SceneChanged event exactly as reflectionJson() prints
// it: as large as the scene (3.2 MB for 16,384 objects, some 200 ms through reflection), the
// one event a logger may get ten of a second. Only valid while sceneChangedJsonMatchesSchema().
void appendSceneChangedJson(const v1::ServerMessage& message, std::string& out);
bool sceneChangedJsonMatchesSchema(std::string* why = nullptr);

// protobuf's own printer with handlog's options: MessageToJsonString, primitive fields
// with default values included, no whitespace. "{}" if it fails.
std::string reflectionJson(const google::protobuf::Message& message);

// One JSON line without the newline: appendFrameJson() for a Frame whose schema matches,
// appendSceneChangedJson() for a SceneChanged event whose schema matches, reflectionJson()
// otherwise.
void appendJsonLine(const google::protobuf::Message& message, std::string& out);

} // namespace handd::handlog
