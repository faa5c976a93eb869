// The renderer's unit meshes as triangle lists of (position, normal).
#pragma once

#include <vector>

#include "clients/handview/scene/frame_scene.hpp"

namespace handd::view {

struct MeshData {
    std::vector<float> vertices; // x y z nx ny nz per vertex, three vertices a triangle
    int vertexCount() const { return static_cast<int>(vertices.size() / 6); }
};

// Cube [-1, 1]^3 with flat faces; sphere of radius 1; cylinder of radius 1, z in [-1, 1],
// with caps.
MeshData makeMesh(Mesh mesh);

} // namespace handd::view
