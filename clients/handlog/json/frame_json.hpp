// handlog's JSON lines: a hand-written emitter for Frame, reflection for everything else.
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

// protobuf's own printer with handlog's options: MessageToJsonString, primitive fields
// with default values included, no whitespace. "{}" if it fails.
std::string reflectionJson(const google::protobuf::Message& message);

// One JSON line without the newline: appendFrameJson() for a Frame whose schema matches,
// reflectionJson() otherwise.
void appendJsonLine(const google::protobuf::Message& message, std::string& out);

} // namespace handd::handlog
