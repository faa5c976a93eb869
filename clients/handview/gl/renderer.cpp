// The GL side of handview: three unit meshes, one lit shader, one flat 2D shader for text.
#include "clients/handview/gl/renderer.hpp"

#include <stdexcept>
#include <string>

#include <glm/gtc/type_ptr.hpp>

#include "clients/handview/gl/gl_api.hpp"
#include "clients/handview/gl/meshes.hpp"
#include "clients/handview/scene/font.hpp"

namespace handd::view {

namespace {

// Headlight shading: 60 % ambient + 40 % by the normal's facing; the palette is chosen so
// that this range keeps the colours apart (palette.hpp).
constexpr const char* kSolidVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_mvp;
uniform mat3 u_normal;
out vec3 v_normal;
void main() {
    v_normal = u_normal * a_normal;
    gl_Position = u_mvp * vec4(a_position, 1.0);
}
)";

constexpr const char* kSolidFragment = R"(#version 330 core
in vec3 v_normal;
uniform vec4 u_colour;
out vec4 o_colour;
void main() {
    float facing = abs(normalize(v_normal).z);
    o_colour = vec4(u_colour.rgb * (0.6 + 0.4 * facing), u_colour.a);
}
)";

constexpr const char* kFlatVertex = R"(#version 330 core
layout(location = 0) in vec2 a_pixel;
layout(location = 1) in vec4 a_colour;
uniform vec2 u_viewport;
out vec4 v_colour;
void main() {
    v_colour = a_colour;
    gl_Position = vec4(a_pixel.x / u_viewport.x * 2.0 - 1.0, 1.0 - a_pixel.y / u_viewport.y * 2.0,
                       0.0, 1.0);
}
)";

constexpr const char* kFlatFragment = R"(#version 330 core
in vec4 v_colour;
out vec4 o_colour;
void main() { o_colour = v_colour; }
)";

constexpr float kPanelAlpha = 0.78f;

GLuint compile(GLenum kind, const char* source) {
    const GLuint s = glCreateShader(kind);
    glShaderSource(s, 1, &source, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048];
        glGetShaderInfoLog(s, sizeof(log), nullptr, log);
        throw std::runtime_error(std::string("shader: ") + log);
    }
    return s;
}

GLuint program(const char* vertex, const char* fragment) {
    const GLuint p = glCreateProgram();
    const GLuint v = compile(GL_VERTEX_SHADER, vertex), f = compile(GL_FRAGMENT_SHADER, fragment);
    glAttachShader(p, v);
    glAttachShader(p, f);
    glLinkProgram(p);
    glDeleteShader(v);
    glDeleteShader(f);
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[2048];
        glGetProgramInfoLog(p, sizeof(log), nullptr, log);
        throw std::runtime_error(std::string("shader link: ") + log);
    }
    return p;
}

struct GpuMesh {
    GLuint vao = 0, vbo = 0;
    GLsizei count = 0;
};

GpuMesh upload(const MeshData& data) {
    GpuMesh m;
    glGenVertexArrays(1, &m.vao);
    glGenBuffers(1, &m.vbo);
    glBindVertexArray(m.vao);
    glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.vertices.size() * sizeof(float)),
                 data.vertices.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<void*>(3 * sizeof(float)));
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);
    m.count = data.vertexCount();
    return m;
}

// Text and panels as coloured pixel quads: x y r g b a per vertex.
struct FlatBatch {
    std::vector<float> v;
    void quad(float x, float y, float w, float h, const Rgb& c, float a) {
        const float xs[] = {x, x + w, x + w, x, x + w, x};
        const float ys[] = {y, y, y + h, y, y + h, y + h};
        for (int i = 0; i < 6; ++i)
            v.insert(v.end(), {xs[i], ys[i], c.r, c.g, c.b, a});
    }
    void text(const std::string& s, int x, int y, int scale, const Rgb& c) {
        for (std::size_t i = 0; i < s.size(); ++i) {
            const Glyph& g = glyph(s[i]);
            const int gx = x + static_cast<int>(i) * kGlyphAdvance * scale;
            for (int r = 0; r < kGlyphHeight; ++r)
                for (int col = 0; col < kGlyphWidth; ++col)
                    if (g[static_cast<std::size_t>(r)] & (1 << (4 - col)))
                        quad(static_cast<float>(gx + col * scale),
                             static_cast<float>(y + r * scale), static_cast<float>(scale),
                             static_cast<float>(scale), c, 1.0f);
        }
    }
};

} // namespace

struct Renderer::Gl {
    GLuint solid = 0, flat = 0;
    GLint u_mvp = -1, u_normal = -1, u_colour = -1, u_viewport = -1;
    std::array<GpuMesh, 3> meshes;
    GLuint flat_vao = 0, flat_vbo = 0;
};

Renderer::Renderer()
    : gl_(std::make_unique<Gl>()) {
    gl_->solid = program(kSolidVertex, kSolidFragment);
    gl_->flat = program(kFlatVertex, kFlatFragment);
    gl_->u_mvp = glGetUniformLocation(gl_->solid, "u_mvp");
    gl_->u_normal = glGetUniformLocation(gl_->solid, "u_normal");
    gl_->u_colour = glGetUniformLocation(gl_->solid, "u_colour");
    gl_->u_viewport = glGetUniformLocation(gl_->flat, "u_viewport");
    for (Mesh m : {Mesh::Cube, Mesh::Sphere, Mesh::Cylinder})
        gl_->meshes[static_cast<std::size_t>(m)] = upload(makeMesh(m));
    glGenVertexArrays(1, &gl_->flat_vao);
    glGenBuffers(1, &gl_->flat_vbo);
    glBindVertexArray(gl_->flat_vao);
    glBindBuffer(GL_ARRAY_BUFFER, gl_->flat_vbo);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<void*>(2 * sizeof(float)));
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);
    glBindVertexArray(0);
}

Renderer::~Renderer() {
    for (auto& m : gl_->meshes) {
        glDeleteBuffers(1, &m.vbo);
        glDeleteVertexArrays(1, &m.vao);
    }
    glDeleteBuffers(1, &gl_->flat_vbo);
    glDeleteVertexArrays(1, &gl_->flat_vao);
    glDeleteProgram(gl_->solid);
    glDeleteProgram(gl_->flat);
}

void Renderer::draw(const FrameScene* scene, const OrbitCamera& camera, Viewport viewport,
                    const std::vector<Panel>& overlay, const RenderOptions& options,
                    int framebuffer_scale) {
    glViewport(0, 0, viewport.width * framebuffer_scale, viewport.height * framebuffer_scale);
    glClearColor(kBackground.r, kBackground.g, kBackground.b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);

    const glm::dmat4 view = camera.view();
    const glm::dmat4 view_projection = camera.projection(viewport.aspect()) * view;
    glUseProgram(gl_->solid);
    auto drawAll = [&](const std::vector<Solid>& solids, float alpha) {
        for (const auto& s : solids) {
            const glm::mat4 mvp(view_projection * s.world_from_mesh);
            const glm::mat3 normal(
                glm::transpose(glm::inverse(glm::dmat3(view * s.world_from_mesh))));
            glUniformMatrix4fv(gl_->u_mvp, 1, GL_FALSE, glm::value_ptr(mvp));
            glUniformMatrix3fv(gl_->u_normal, 1, GL_FALSE, glm::value_ptr(normal));
            glUniform4f(gl_->u_colour, s.colour.r, s.colour.g, s.colour.b, alpha);
            const GpuMesh& m = gl_->meshes[static_cast<std::size_t>(s.mesh)];
            glBindVertexArray(m.vao);
            glDrawArrays(GL_TRIANGLES, 0, m.count);
        }
    };
    if (scene != nullptr) {
        drawAll(scene->hand, 1.0f);
        drawAll(scene->objects, 1.0f);
        if (!scene->ghost.empty()) {
            glEnable(GL_BLEND);
            glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
            glDepthMask(GL_FALSE);
            drawAll(scene->ghost, options.ghost_alpha);
            glDepthMask(GL_TRUE);
            glDisable(GL_BLEND);
        }
        if (options.sensors_on_top)
            glClear(GL_DEPTH_BUFFER_BIT);
        drawAll(scene->normals, 1.0f);
        drawAll(scene->sensors, 1.0f);
    }

    FlatBatch batch;
    for (const auto& p : overlay) {
        batch.quad(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.width),
                   static_cast<float>(p.height), kPanel, kPanelAlpha);
        const int pad = panelPadding(p.scale);
        for (std::size_t i = 0; i < p.lines.size(); ++i)
            batch.text(p.lines[i].text, p.x + pad,
                       p.y + pad + static_cast<int>(i) * kLineAdvance * p.scale, p.scale,
                       p.lines[i].colour);
    }
    if (!batch.v.empty()) {
        glDisable(GL_DEPTH_TEST);
        glEnable(GL_BLEND);
        glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        glUseProgram(gl_->flat);
        glUniform2f(gl_->u_viewport, static_cast<float>(viewport.width),
                    static_cast<float>(viewport.height));
        glBindVertexArray(gl_->flat_vao);
        glBindBuffer(GL_ARRAY_BUFFER, gl_->flat_vbo);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(batch.v.size() * sizeof(float)),
                     batch.v.data(), GL_STREAM_DRAW);
        glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(batch.v.size() / 6));
        glDisable(GL_BLEND);
    }
    glBindVertexArray(0);
    glUseProgram(0);
}

} // namespace handd::view
