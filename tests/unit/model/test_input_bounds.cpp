// Every model input checked against physical bounds: hand, scene and calibration files,
// objects from the wire, the posture search's iteration bound on absurd limits.
// links: handd_config handd_messages
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "config/calibration_file.hpp"
#include "config/config_error.hpp"
#include "config/hand_file.hpp"
#include "config/scene_file.hpp"
#include "messages/convert.hpp"
#include "model/bounds.hpp"
#include "model/posture.hpp"

using namespace handd;

namespace {

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const config::ConfigError& e) {
        return e.what();
    }
    return "";
}

v1::Object sphereMessage(double radius) {
    v1::Object o;
    o.set_id(3);
    o.mutable_shape()->set_kind(v1::SHAPE_KIND_SPHERE);
    o.mutable_shape()->set_radius(radius);
    o.mutable_world_from_object()->mutable_orientation()->set_w(1.0);
    o.set_mu_max(0.5);
    return o;
}

std::string sceneOf(int n) {
    std::string text;
    for (int i = 0; i < n; ++i)
        text += "[[object]]\nid = " + std::to_string(i) +
                "\nshape = \"sphere\"\nradius = 0.01\nposition = [" + std::to_string(i % 128) +
                "e-2, " + std::to_string(i / 128) + "e-2, 0.0]\n";
    return text;
}

} // namespace

TEST(HandBounds, DefaultsAreWithinBounds) {
    EXPECT_EQ(model::bounds::handProblem(model::HandGeometry::defaults()), "");
    EXPECT_EQ(model::bounds::handProblem(model::HandGeometry::defaults(true)), "");
}

TEST(HandBounds, AbsurdJointLimitsAreRefusedNamingFileAndKey) {
    const std::string e = errorOf(
        [] { config::parseHandFile("[finger.index]\nflex1 = [-1e300, 1e300]\n", "hand.toml"); });
    EXPECT_NE(e.find("hand.toml: finger.index.flex1"), std::string::npos) << e;
    EXPECT_NE(e.find("pi"), std::string::npos) << e;
}

TEST(HandBounds, LengthsAndRadiiWithinAMillimetreAndTenMetres) {
    EXPECT_NE(errorOf([] {
                  config::parseHandFile("[finger.ring]\nsegments = [0.04, 0.0005, 0.02]\n",
                                        "h.toml");
              }).find("h.toml: finger.ring.segments[1]"),
              std::string::npos);
    EXPECT_NE(errorOf([] {
                  config::parseHandFile("sensor_radius = 11.0\n", "h.toml");
              }).find("sensor_radius"),
              std::string::npos);
    EXPECT_EQ(errorOf([] { config::parseHandFile("sensor_radius = 0.01\n", "h.toml"); }), "");
}

TEST(SceneBounds, RadiusOf1e300AndNaNOrientationRefusedFromTheWire) {
    std::string error;
    EXPECT_FALSE(messages::objectFromProto(sphereMessage(1e300), error));
    EXPECT_NE(error.find("radius"), std::string::npos) << error;
    auto nan = sphereMessage(0.05);
    nan.mutable_world_from_object()->mutable_orientation()->set_x(std::nan(""));
    error.clear();
    EXPECT_FALSE(messages::objectFromProto(nan, error));
    EXPECT_NE(error.find("orientation"), std::string::npos) << error;
    auto huge = sphereMessage(0.05);
    huge.mutable_world_from_object()->mutable_orientation()->set_w(1e300);
    huge.mutable_world_from_object()->mutable_orientation()->set_x(1e300);
    EXPECT_FALSE(messages::objectFromProto(huge, error)); // its norm overflows
    EXPECT_TRUE(messages::objectFromProto(sphereMessage(0.05), error)) << error;
}

TEST(SceneBounds, FileWithAHugeBoxNamesTheKey) {
    const std::string e = errorOf([] {
        config::parseScene("[[object]]\nid = 1\nshape = \"box\"\nhalf_extents = [0.1, 20.0, "
                           "0.1]\nposition = [0.0, 0.0, 0.0]\n",
                           "s.toml", 1.0);
    });
    EXPECT_NE(e.find("s.toml: object[0].half_extents[1]"), std::string::npos) << e;
}

TEST(SceneBounds, TheDocumentedMaximumLoadsAndOneMoreIsRefused) {
    EXPECT_EQ(config::parseScene(sceneOf(16384), "max.toml", 1.0).size(), 16384u);
    const std::string e = errorOf([] { config::parseScene(sceneOf(16385), "big.toml", 1.0); });
    EXPECT_NE(e.find("big.toml: object: expected at most 16384 objects (got 16385)"),
              std::string::npos)
        << e;
}

TEST(CalibrationBounds, GainsMustBeFiniteAndBounded) {
    std::string gains = "layout = \"5dt5\"\ngain = [1.0, 1.0, 1e300, 1.0, 1.0]\n";
    const std::string e = errorOf([&] { config::parseCalibration(gains, "c.toml"); });
    EXPECT_NE(e.find("c.toml: gain[2]"), std::string::npos) << e;
}

// The posture search's root finds are bounded whatever the limits: with +-1e300 (or NaN) and
// the hand inside a large object, the correction returns (it used to loop for ever).
TEST(PostureBound, AbsurdLimitsInsideALargeObjectStillReturn) {
    for (double lo : {-1e300, std::nan("")}) {
        model::HandGeometry hand = model::HandGeometry::defaults();
        for (auto& f : hand.fingers)
            for (auto& l : f.limits)
                l = model::JointLimit{lo, -lo};
        model::Object big;
        big.id = 1;
        big.shape.kind = model::ShapeKind::Sphere;
        big.shape.radius = 5.0;
        const std::vector<model::Object> objects{big};
        std::vector<model::PostureTarget> targets(static_cast<std::size_t>(hand.sensor_count));
        for (auto& t : targets) {
            t.state = model::SensorState::Correction;
            t.object = 0;
        }
        model::JointAngles measured{};
        for (auto& a : measured)
            a = 0.3;
        model::JointAngles corrected{};
        model::PostureOutcome outcome;
        model::correctPosture(hand, model::Pose{}, measured, objects, targets, 1e-5, corrected,
                              outcome);
        // The sensors cannot leave a 5 m sphere by turning joints: flagged, not hung.
        EXPECT_TRUE(outcome.limit_reached[0]);
    }
}
