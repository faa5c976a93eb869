// The pure step of handview: from a Welcome and a Frame to what is drawn where, in world
// coordinates, with no GL; the renderer draws it and the tests project it.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "clients/handview/scene/palette.hpp"
#include "handd/v1/handd.pb.h"

namespace handd::view {

// The renderer's unit meshes: Cube spans [-1, 1]^3, Sphere has radius 1, Cylinder radius 1
// along z in [-1, 1].
enum class Mesh { Cube, Sphere, Cylinder };

struct Solid {
    Mesh mesh = Mesh::Cube;
    glm::dmat4 world_from_mesh{1.0};
    Rgb colour;
};

struct Capsule {
    glm::dvec3 a{0.0}, b{0.0};
    double radius = 0.0;
};

struct SensorMark {
    int hand = 0; // the frame's hand (minor 9: 0 or 1)
    int index = 0;
    v1::SensorState state = v1::SENSOR_STATE_UNSPECIFIED;
    glm::dvec3 centre{0.0};          // displayed centre (the corrected posture)
    glm::dmat3 world_from_cube{1.0}; // the cube is aligned with its segment
    double half_size = 0.0;
    Rgb colour;
    bool touching = false; // a normal is drawn
    glm::dvec3 normal{0.0};
};

struct ObjectMark {
    int id = 0;
    v1::Shape shape; // kind SHAPE_KIND_UNSPECIFIED when the Welcome's scene lacks the id
    glm::dmat4 world_from_object{1.0};
    v1::GraspState grasp = v1::GRASP_STATE_UNSPECIFIED;
};

enum class HandStyle { Bones, OpenXrJoints };

struct SceneOptions {
    HandStyle style = HandStyle::Bones;
    bool ghost = false;           // the measured hand, translucent
    bool normals = true;          // each touching sensor's normal
    double normal_length = 0.025; // m
};

struct FrameScene {
    // Draw order: hand and objects (depth-tested), the ghost (blended, no depth writes),
    // then sensors and normals over everything (depth cleared first; see renderer).
    std::vector<Solid> hand;
    std::vector<Solid> objects;
    std::vector<Solid> ghost;
    std::vector<Solid> sensors;
    std::vector<Solid> normals;

    std::vector<SensorMark> sensor_marks;
    std::vector<ObjectMark> object_marks;
    std::vector<Capsule>
        hand_capsules; // the opaque hands, as capsules (joints: a == b), hand 0 first
    std::vector<int> unknown_objects; // frame object ids the Welcome's scene does not name

    glm::dvec3 centre{0.0}; // what a camera should look at: the hand and the objects near it
    double radius = 0.1;
};

// Every hand of the frame (minor 9: `hands` of a two-hand daemon, else the top level), each
// with its own HandModel from the Welcome (`hands`, else `hand`).
FrameScene buildScene(const v1::Welcome& welcome, const v1::Frame& frame,
                      const SceneOptions& options);

// Unit meshes placed: a capsule's cylinder (its caps are spheres), a segment's cylinder.
glm::dmat4 cylinderBetween(const glm::dvec3& a, const glm::dvec3& b, double radius);
glm::dmat4 sphereAt(const glm::dvec3& centre, double radius);

glm::dvec3 toVec(const v1::Vec3& v);
glm::dquat toQuat(const v1::Quat& q); // identity when absent/zero
glm::dmat4 toMat(const v1::Pose& pose);

} // namespace handd::view
