// Scene file parsing: values of each shape and every kind of error message.
// links: handd_config
#include <gtest/gtest.h>

#include "config/config_error.hpp"
#include "config/scene_file.hpp"

using handd::config::ConfigError;
using handd::config::parseScene;
using handd::model::ShapeKind;

namespace {

// The message of the ConfigError a scene text raises, "" when it parses.
std::string errorOf(const std::string& text) {
    try {
        parseScene(text, "scene.toml", 0.5);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

const char* kSphere =
    "[[object]]\nid = 1\nshape = \"sphere\"\nradius = 0.04\nposition = [0, 0.1, 0.05]\n";

} // namespace

TEST(SceneFile, ParsesEveryShape) {
    const auto objects = parseScene(R"(
[[object]]
id = 3
shape = "sphere"
radius = 0.04
position = [0.0, 0.1, 0.05]
mu_max = 0.8

[[object]]
id = 4
shape = "cylinder"
radius = 0.02
half_height = 0.06
position = [1, 2, 3]
orientation = [2.0, 0.0, 0.0, 0.0]

[[object]]
id = 5
shape = "box"
half_extents = [0.01, 0.02, 0.03]
position = [0, 0, 0]
orientation = [1, 1, 0, 0]
)",
                                    "scene.toml", 0.3);
    ASSERT_EQ(objects.size(), 3u);
    EXPECT_EQ(objects[0].id, 3);
    EXPECT_EQ(objects[0].shape.kind, ShapeKind::Sphere);
    EXPECT_DOUBLE_EQ(objects[0].shape.radius, 0.04);
    EXPECT_DOUBLE_EQ(objects[0].world_from_object.position.y, 0.1);
    EXPECT_DOUBLE_EQ(objects[0].mu_max, 0.8);

    EXPECT_EQ(objects[1].shape.kind, ShapeKind::Cylinder);
    EXPECT_DOUBLE_EQ(objects[1].shape.half_height, 0.06);
    EXPECT_DOUBLE_EQ(objects[1].world_from_object.position.z, 3.0);    // an integer is a number
    EXPECT_DOUBLE_EQ(objects[1].world_from_object.orientation.w, 1.0); // normalised
    EXPECT_DOUBLE_EQ(objects[1].mu_max, 0.3);                          // the default

    EXPECT_EQ(objects[2].shape.kind, ShapeKind::Box);
    EXPECT_DOUBLE_EQ(objects[2].shape.half_extents.z, 0.03);
    EXPECT_NEAR(objects[2].world_from_object.orientation.w, std::sqrt(0.5), 1e-15);
    EXPECT_NEAR(objects[2].world_from_object.orientation.x, std::sqrt(0.5), 1e-15);
    EXPECT_EQ(objects[2].world_from_object.orientation.y, 0.0);
}

TEST(SceneFile, EmptyFileIsAnEmptyScene) {
    EXPECT_TRUE(parseScene("", "s.toml", 0.5).empty());
}

TEST(SceneFile, NonPositiveSizeNamesFileObjectAndKey) {
    std::string text = std::string(kSphere) + "[[object]]\nid = 2\nshape = \"sphere\"\nradius = 0\n"
                                              "position = [0, 0, 0]\n";
    EXPECT_EQ(errorOf(text), "scene.toml: object[1].radius: expected a positive number");
    EXPECT_EQ(errorOf("[[object]]\nid = 1\nshape = \"box\"\nhalf_extents = [0.1, -1, 0.1]\n"
                      "position = [0, 0, 0]\n"),
              "scene.toml: object[0].half_extents[1]: expected a positive number");
}

TEST(SceneFile, DuplicateIds) {
    EXPECT_EQ(errorOf(std::string(kSphere) + kSphere),
              "scene.toml: object[1].id: expected a unique id (1 is used twice)");
}

TEST(SceneFile, UnknownShape) {
    EXPECT_EQ(errorOf("[[object]]\nid = 1\nshape = \"cone\"\nposition = [0, 0, 0]\n"),
              "scene.toml: object[0].shape: expected \"sphere\", \"cylinder\" or \"box\" (got "
              "\"cone\")");
}

TEST(SceneFile, MissingKeys) {
    EXPECT_EQ(errorOf("[[object]]\nshape = \"sphere\"\nradius = 1\nposition = [0, 0, 0]\n"),
              "scene.toml: object[0].id: expected a value (missing key)");
    EXPECT_EQ(
        errorOf("[[object]]\nid = 1\nshape = \"cylinder\"\nradius = 1\nposition = [0, 0, 0]\n"),
        "scene.toml: object[0].half_height: expected a value (missing key)");
    EXPECT_EQ(errorOf("[[object]]\nid = 1\nshape = \"sphere\"\nradius = 1\n"),
              "scene.toml: object[0].position: expected a value (missing key)");
}

TEST(SceneFile, UnknownKeys) {
    // half_height belongs to cylinders; on a sphere it is probably a mistake.
    EXPECT_NE(errorOf(std::string(kSphere) + "half_height = 1\n")
                  .find("scene.toml: object[0].half_height: expected no such key"),
              std::string::npos);
    EXPECT_NE(errorOf(std::string(kSphere) + "[extra]\n").find("scene.toml: extra:"),
              std::string::npos);
}

TEST(SceneFile, WrongTypes) {
    EXPECT_EQ(
        errorOf("[[object]]\nid = \"one\"\nshape = \"sphere\"\nradius = 1\nposition = [0, 0, 0]\n"),
        "scene.toml: object[0].id: expected an integer");
    EXPECT_EQ(errorOf("[[object]]\nid = 1\nshape = \"sphere\"\nradius = 1\nposition = [0, 0]\n"),
              "scene.toml: object[0].position: expected an array of 3 numbers");
    EXPECT_EQ(
        errorOf("[[object]]\nid = 1\nshape = \"sphere\"\nradius = 1\nposition = [0, \"a\", 0]\n"),
        "scene.toml: object[0].position[1]: expected a number");
    EXPECT_EQ(errorOf("object = 3\n"),
              "scene.toml: object: expected an array of tables ([[object]])");
}

TEST(SceneFile, ZeroQuaternionRejected) {
    EXPECT_EQ(errorOf(std::string(kSphere) + "orientation = [0, 0, 0, 0]\n"),
              "scene.toml: object[0].orientation: expected a non-zero quaternion [w, x, y, z]");
}

TEST(SceneFile, NegativeMuRejected) {
    EXPECT_EQ(errorOf(std::string(kSphere) + "mu_max = -0.1\n"),
              "scene.toml: object[0].mu_max: expected a non-negative number");
}

TEST(SceneFile, SyntaxErrorNamesFileAndLine) {
    const std::string e = errorOf("[[object]]\nid = = 1\n");
    EXPECT_EQ(e.rfind("scene.toml:2:", 0), 0u) << e;
}

TEST(SceneFile, MissingFileNamesIt) {
    try {
        handd::config::loadSceneFile("/nonexistent/scene.toml", 0.5);
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_EQ(std::string(e.what()), "/nonexistent/scene.toml: cannot open the scene file: "
                                         "No such file or directory");
    }
}

// The [[object]] headers are counted before toml++ parses anything: 16,385 of them are refused
// by their count although the text would fail to parse further on.
TEST(SceneFile, TooManyObjectsAreCountedBeforeTheParse) {
    std::string text;
    for (int i = 0; i < 16385; ++i)
        text += (i % 2 ? "  [[ object ]]\n" : "[[object]]\n");
    text += "id = = 1\n";
    EXPECT_EQ(errorOf(text), "scene.toml: object: expected at most 16384 objects (got 16385)");
    EXPECT_EQ(handd::config::countObjectHeaders("[[object]]\n# [[object]]\nx = \"[[object]]\"\n"
                                                "[[objects]]\n[object]\n\t[[object]] # c\n"),
              2u);
}

TEST(SceneFile, ADirectoryIsRefusedNotReadAsAnEmptyScene) {
    try {
        handd::config::loadSceneFile(::testing::TempDir(), 0.5);
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find(": not a regular file (a directory)"),
                  std::string::npos)
            << e.what();
    }
}

// The 100 m bound is per coordinate (docs/configuration.md, model/bounds.hpp): a cube, so a
// corner 173 m from the origin loads and one coordinate past 100 m does not.
TEST(SceneFile, PositionsAreBoundedPerCoordinate) {
    auto at = [](const std::string& position) {
        return errorOf(
            "[[object]]\nid = 1\nshape = \"sphere\"\nradius = 0.04\nposition = " + position + "\n");
    };
    EXPECT_EQ(at("[70.8, 70.8, 0]"), "");
    EXPECT_EQ(at("[100, 100, 100]"), "");
    EXPECT_EQ(at("[-100, 0, -100]"), "");
    EXPECT_EQ(at("[101, 0, 0]"),
              "scene.toml: object[0].position: expected finite coordinates within 100 m");
    EXPECT_EQ(at("[0, 0, -100.5]"),
              "scene.toml: object[0].position: expected finite coordinates within 100 m");
}
