// Unit cube, UV sphere and capped cylinder.
#include "clients/handview/gl/meshes.hpp"

#include <cmath>

#include <glm/glm.hpp>

namespace handd::view {

namespace {

constexpr int kSphereSlices = 32, kSphereStacks = 16;
constexpr int kCylinderSlices = 32;

void vertex(MeshData& m, const glm::vec3& p, const glm::vec3& n) {
    m.vertices.insert(m.vertices.end(), {p.x, p.y, p.z, n.x, n.y, n.z});
}

MeshData cube() {
    MeshData m;
    for (int axis = 0; axis < 3; ++axis)
        for (float sign : {-1.0f, 1.0f}) {
            glm::vec3 n(0.0f);
            n[axis] = sign;
            glm::vec3 u(0.0f), v(0.0f);
            u[(axis + 1) % 3] = 1.0f;
            v[(axis + 2) % 3] = 1.0f;
            const glm::vec3 c = n;
            const glm::vec3 corners[4] = {c - u - v, c + u - v, c + u + v, c - u + v};
            for (int i : {0, 1, 2, 0, 2, 3})
                vertex(m, corners[i], n);
        }
    return m;
}

glm::vec3 spherePoint(int slice, int stack) {
    const float theta = 2.0f * static_cast<float>(M_PI) * static_cast<float>(slice) / kSphereSlices;
    const float phi = static_cast<float>(M_PI) * static_cast<float>(stack) / kSphereStacks;
    return {std::sin(phi) * std::cos(theta), std::sin(phi) * std::sin(theta), std::cos(phi)};
}

MeshData sphere() {
    MeshData m;
    for (int j = 0; j < kSphereStacks; ++j)
        for (int i = 0; i < kSphereSlices; ++i) {
            const glm::vec3 a = spherePoint(i, j), b = spherePoint(i + 1, j),
                            c = spherePoint(i + 1, j + 1), d = spherePoint(i, j + 1);
            for (const auto& p : {a, c, b, a, d, c})
                vertex(m, p, p);
        }
    return m;
}

MeshData cylinder() {
    MeshData m;
    for (int i = 0; i < kCylinderSlices; ++i) {
        auto at = [](int k) {
            const float t =
                2.0f * static_cast<float>(M_PI) * static_cast<float>(k) / kCylinderSlices;
            return glm::vec2(std::cos(t), std::sin(t));
        };
        const glm::vec2 p = at(i), q = at(i + 1);
        const glm::vec3 p0(p, -1.0f), p1(p, 1.0f), q0(q, -1.0f), q1(q, 1.0f);
        const glm::vec3 np(p, 0.0f), nq(q, 0.0f);
        vertex(m, p0, np), vertex(m, q0, nq), vertex(m, q1, nq);
        vertex(m, p0, np), vertex(m, q1, nq), vertex(m, p1, np);
        const glm::vec3 top(0, 0, 1), bottom(0, 0, -1);
        vertex(m, top, top), vertex(m, p1, top), vertex(m, q1, top);
        vertex(m, bottom, bottom), vertex(m, q0, bottom), vertex(m, p0, bottom);
    }
    return m;
}

} // namespace

MeshData makeMesh(Mesh mesh) {
    switch (mesh) {
    case Mesh::Cube:
        return cube();
    case Mesh::Sphere:
        return sphere();
    case Mesh::Cylinder:
        return cylinder();
    }
    return {};
}

} // namespace handd::view
