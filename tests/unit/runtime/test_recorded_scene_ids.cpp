// A recorded scene is held to the scene file's ids, 0..INT32_MAX: -1 is the frames' "no object".
// links: handd_runtime handd_recording_input handd_messages handd_config
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "daemon/runtime/recording_check.hpp"
#include "handd/v1/handd.pb.h"
#include "recording/input/input_format.hpp"
#include "recording/input/input_reader.hpp"
#include "recording/input/input_recording.hpp"
#include "tests/unit/harness/sim_recording_header.hpp"

using namespace handd;
using namespace handd::recording;

namespace {

std::string header() {
    return handd::testing::simRecordingHeader();
}

// A recording of one scene of two spheres, the second with `second_id`, then a tick.
InputRecording withScene(int second_id) {
    v1::Scene scene;
    for (int id : {3, second_id}) {
        v1::Object* o = scene.add_objects();
        o->set_id(id);
        o->mutable_shape()->set_kind(v1::SHAPE_KIND_SPHERE);
        o->mutable_shape()->set_radius(0.02);
        o->mutable_world_from_object()->mutable_position()->set_y(0.1 * id);
        o->mutable_world_from_object()->mutable_orientation()->set_w(1.0);
        o->set_mu_max(0.5);
    }
    const std::string path = ::testing::TempDir() + "rec_scene_ids.handdrec";
    std::ofstream(path, std::ios::binary)
        << header() + encodeRecord(RecordType::Scene, scene.SerializeAsString()) +
               encodeRecord(RecordType::Tick, encodeTick(TickRecord{1, 0.001, 1000, 0, 0}));
    return loadInputRecording(path);
}

} // namespace

TEST(RecordedSceneIds, AnObjectWithTheNoObjectIdIsRefusedNamingItsIndex) {
    const std::string problem = runtime::recordingProblem(withScene(-1));
    EXPECT_NE(problem.find("object[1]: object -1: id: expected an integer in 0..2147483647"),
              std::string::npos)
        << problem;
    EXPECT_EQ(runtime::recordingProblem(withScene(0)), "");
}
