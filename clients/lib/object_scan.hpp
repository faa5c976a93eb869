// The object fields of a frame dropped unparsed, for the kept scene (a LATEST read's conflation).
#pragma once

#include <string>
#include <string_view>

#include "handd/v1/handd.pb.h"

namespace handd::client {

// `bytes` is a ServerMessage certainlyFrame() accepted (nothing but frame records). `out` gets
// that frame's seq, objects, objects_scope and objects_base_seq, and nothing else: the fields
// the kept scene needs, without parsing the hand, sensors and joints of a frame no one reads.
// `scratch` holds those fields' bytes between calls. false: the bytes do not parse.
bool scanFrameObjects(std::string_view bytes, v1::Frame& out, std::string& scratch);

} // namespace handd::client
