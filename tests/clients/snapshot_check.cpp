// Where things must be in a snapshot, from the same projection the renderer uses.
#include "tests/clients/snapshot_check.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "clients/handview/scene/palette.hpp"

namespace handd::testing {

using view::Rgb;

namespace {

struct Entry {
    PixelClass c;
    Rgb rgb;
    double min_scale, max_scale;
};

constexpr double kShadeMin = 0.5, kShadeMax = 1.05; // renderer: 0.6..1.0, plus rounding
const Entry kPalette[] = {
    {PixelClass::Background, view::kBackground, 0.97, 1.03},
    {PixelClass::Bone, view::kBone, kShadeMin, kShadeMax},
    {PixelClass::Free, view::kFree, kShadeMin, kShadeMax},
    {PixelClass::Correction, view::kCorrection, kShadeMin, kShadeMax},
    {PixelClass::Contact, view::kContact, kShadeMin, kShadeMax},
    {PixelClass::Object, view::kObject, kShadeMin, kShadeMax},
    {PixelClass::Normal, view::kNormal, 1.0, 1.0},
};
constexpr double kTolerance = 0.12;

PixelClass stateClass(int state) {
    switch (state) {
    case v1::SENSOR_STATE_CORRECTION:
        return PixelClass::Correction;
    case v1::SENSOR_STATE_CONTACT:
        return PixelClass::Contact;
    default:
        return PixelClass::Free;
    }
}

struct Projected {
    glm::dvec2 p;
    double depth; // distance from the eye
    double ppm;   // pixels per metre there
    bool ok;
};

Projected project(const view::OrbitCamera& cam, view::Viewport vp, const glm::dvec3& w) {
    const auto p = view::projectToPixel(cam, vp, w);
    if (!p)
        return {{0, 0}, 0, 0, false};
    return {{p->x, p->y}, glm::length(w - cam.eye()), view::pixelsPerMetre(cam, vp, w), true};
}

double segmentDistance(const glm::dvec2& q, const glm::dvec2& a, const glm::dvec2& b) {
    const glm::dvec2 d = b - a;
    const double len2 = glm::dot(d, d);
    const double t = len2 > 0.0 ? std::clamp(glm::dot(q - a, d) / len2, 0.0, 1.0) : 0.0;
    return glm::length(q - (a + t * d));
}

// Screen areas where a thing may cover the background: discs and thick segments.
struct Footprint {
    glm::dvec2 a, b;
    double radius;
    double depth = 0.0; // of the nearest point, from the eye
    bool covers(const glm::dvec2& q) const { return segmentDistance(q, a, b) < radius; }
};

// A cube's silhouette: the convex hull of its projected corners, grown by `margin` pixels.
struct Hull {
    std::vector<glm::dvec2> points; // counter-clockwise in pixel coordinates
    double depth = 0.0;             // of the nearest corner
    double margin = 1.5;
    bool covers(const glm::dvec2& q) const {
        if (points.size() < 3)
            return false;
        bool inside = true;
        double nearest = 1e300;
        for (std::size_t i = 0; i < points.size(); ++i) {
            const glm::dvec2 a = points[i], b = points[(i + 1) % points.size()];
            const glm::dvec2 e = b - a, w = q - a;
            if (e.x * w.y - e.y * w.x < 0.0)
                inside = false;
            nearest = std::min(nearest, segmentDistance(q, a, b));
        }
        return inside || nearest < margin;
    }
};

Hull cubeHull(const view::SensorMark& s, const view::OrbitCamera& cam, view::Viewport vp) {
    std::vector<glm::dvec2> pts;
    Hull h;
    h.depth = 1e300;
    for (int i = 0; i < 8; ++i) {
        const glm::dvec3 corner((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1);
        const glm::dvec3 w = s.centre + s.world_from_cube * (s.half_size * corner);
        const auto p = view::projectToPixel(cam, vp, w);
        if (!p)
            return {};
        pts.emplace_back(p->x, p->y);
        h.depth = std::min(h.depth, glm::length(w - cam.eye()));
    }
    // Andrew's monotone chain.
    std::sort(pts.begin(), pts.end(),
              [](const auto& a, const auto& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    auto cross = [](const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
        return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    };
    std::vector<glm::dvec2> hull(2 * pts.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0)
            --k;
        hull[k++] = pts[i];
    }
    for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
        while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0)
            --k;
        hull[k++] = pts[i - 1];
    }
    hull.resize(k - 1);
    h.points = std::move(hull);
    return h;
}

struct Layout {
    std::vector<Hull> sensors;
    std::vector<Footprint> hand, objects, normals;
};

double boundingRadius(const v1::Shape& s) {
    switch (s.kind()) {
    case v1::SHAPE_KIND_SPHERE:
        return s.radius();
    case v1::SHAPE_KIND_CYLINDER:
        return std::hypot(s.radius(), s.half_height());
    case v1::SHAPE_KIND_BOX:
        return glm::length(view::toVec(s.half_extents()));
    default:
        return 0.0;
    }
}

Layout footprints(const view::FrameScene& scene, const view::OrbitCamera& cam, view::Viewport vp) {
    Layout l;
    for (const auto& s : scene.sensor_marks) {
        const auto p = project(cam, vp, s.centre);
        l.sensors.push_back(cubeHull(s, cam, vp));
        if (s.touching) {
            const auto q = project(cam, vp, s.centre + 0.025 * s.normal);
            if (p.ok && q.ok)
                l.normals.push_back({p.p, q.p, 4.0});
        }
    }
    for (const auto& c : scene.hand_capsules) {
        const auto a = project(cam, vp, c.a), b = project(cam, vp, c.b);
        if (a.ok && b.ok)
            l.hand.push_back({a.p, b.p, 1.05 * c.radius * std::max(a.ppm, b.ppm) + 2.0,
                              std::min(a.depth, b.depth) - c.radius});
    }
    for (const auto& o : scene.object_marks) {
        const glm::dvec3 centre(o.world_from_object[3]);
        const double bound = boundingRadius(o.shape);
        const auto p = project(cam, vp, centre);
        if (p.ok)
            l.objects.push_back({p.p, p.p, 1.2 * bound * p.ppm + 3.0});
    }
    return l;
}

template <typename T> bool anyCovers(const std::vector<T>& f, const glm::dvec2& q) {
    return std::any_of(f.begin(), f.end(), [&](const T& x) { return x.covers(q); });
}

// Covered by one of `f` nearer than `depth`.
template <typename T>
bool coversInFront(const std::vector<T>& f, const glm::dvec2& q, double depth) {
    return std::any_of(f.begin(), f.end(),
                       [&](const T& x) { return x.depth < depth && x.covers(q); });
}

bool inPanel(const std::vector<view::Panel>& panels, const glm::dvec2& q, double margin) {
    for (const auto& p : panels)
        if (q.x > p.x - margin && q.x < p.x + p.width + margin && q.y > p.y - margin &&
            q.y < p.y + p.height + margin)
            return true;
    return false;
}

bool inside(const view::Image& img, const glm::dvec2& q) {
    return q.x >= 0 && q.y >= 0 && q.x < img.width && q.y < img.height;
}

PixelClass at(const view::Image& img, const glm::dvec2& q) {
    return classify(img.at(static_cast<int>(q.x), static_cast<int>(q.y)));
}

std::string where(const glm::dvec2& q) {
    std::ostringstream s;
    s << "(" << static_cast<int>(q.x) << "," << static_cast<int>(q.y) << ")";
    return s.str();
}

void checkSensors(const view::Image& img, const view::FrameScene& scene,
                  const view::OrbitCamera& cam, const std::vector<view::Panel>& panels,
                  const Layout& l, SnapshotReport& r) {
    const view::Viewport vp{img.width, img.height};
    for (std::size_t i = 0; i < scene.sensor_marks.size(); ++i) {
        const auto& s = scene.sensor_marks[i];
        const auto p = project(cam, vp, s.centre);
        if (!p.ok || !inside(img, p.p))
            continue;
        // Pixels of the cube's middle that no nearer cube, normal or panel can cover: the
        // renderer draws sensors over the hand and objects, by depth among themselves.
        const int k = std::max(1, static_cast<int>(0.4 * s.half_size * p.ppm));
        int match = 0, total = 0;
        for (int dy = -k; dy <= k; ++dy)
            for (int dx = -k; dx <= k; ++dx) {
                const glm::dvec2 q = glm::floor(p.p) + glm::dvec2(dx + 0.5, dy + 0.5);
                if (!inside(img, q) || inPanel(panels, q, 1.0) || anyCovers(l.normals, q))
                    continue;
                bool hidden = false;
                for (std::size_t j = 0; j < l.sensors.size() && !hidden; ++j)
                    hidden = j != i && l.sensors[j].depth < p.depth && l.sensors[j].covers(q);
                if (hidden)
                    continue;
                ++total;
                match += at(img, q) == stateClass(s.state) ? 1 : 0;
            }
        if (total < 4)
            continue;
        ++r.sensors_checked;
        r.states_checked.insert(s.state);
        if (match * 10 < total * 8)
            r.failures.push_back("sensor " + std::to_string(s.index) + " (" +
                                 name(stateClass(s.state)) + ") at " + where(p.p) + ": " +
                                 std::to_string(match) + "/" + std::to_string(total) +
                                 " pixels of its colour, centre is " + name(at(img, p.p)));
    }
}

// Points inside a solid project inside its silhouette.
std::vector<glm::dvec3> interiorPoints(const view::ObjectMark& o) {
    std::vector<glm::dvec3> out;
    const auto& s = o.shape;
    constexpr int n = 9;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k) {
                const glm::dvec3 u(2.0 * i / (n - 1) - 1.0, 2.0 * j / (n - 1) - 1.0,
                                   2.0 * k / (n - 1) - 1.0); // [-1, 1]^3
                glm::dvec3 local;
                if (s.kind() == v1::SHAPE_KIND_SPHERE) {
                    if (glm::length(u) > 1.0)
                        continue;
                    local = 0.85 * s.radius() * u;
                } else if (s.kind() == v1::SHAPE_KIND_CYLINDER) {
                    if (glm::length(glm::dvec2(u)) > 1.0)
                        continue;
                    local = glm::dvec3(0.8 * s.radius() * u.x, 0.8 * s.radius() * u.y,
                                       0.85 * s.half_height() * u.z);
                } else if (s.kind() == v1::SHAPE_KIND_BOX) {
                    local = 0.85 * u * view::toVec(s.half_extents());
                } else {
                    continue;
                }
                out.push_back(glm::dvec3(o.world_from_object * glm::dvec4(local, 1.0)));
            }
    return out;
}

void checkObjects(const view::Image& img, const view::FrameScene& scene,
                  const view::OrbitCamera& cam, const std::vector<view::Panel>& panels,
                  const Layout& l, SnapshotReport& r) {
    const view::Viewport vp{img.width, img.height};
    for (const auto& o : scene.object_marks) {
        int match = 0, total = 0;
        std::string first_miss;
        const double bound = boundingRadius(o.shape);
        for (const auto& w : interiorPoints(o)) {
            const auto p = project(cam, vp, w);
            // Sensors and normals are drawn over everything; the hand only where nearer.
            if (!p.ok || !inside(img, p.p) || inPanel(panels, p.p, 2.0) ||
                anyCovers(l.sensors, p.p) || anyCovers(l.normals, p.p) ||
                coversInFront(l.hand, p.p, p.depth + bound))
                continue;
            ++total;
            if (at(img, p.p) == PixelClass::Object)
                ++match;
            else if (first_miss.empty())
                first_miss = where(p.p) + " is " + name(at(img, p.p));
        }
        r.object_points += total;
        if (total < 20 || match * 100 < total * 95)
            r.failures.push_back("object " + std::to_string(o.id) + ": " + std::to_string(match) +
                                 "/" + std::to_string(total) +
                                 " interior points show its colour; " + first_miss);
    }
}

void checkBackground(const view::Image& img, const std::vector<view::Panel>& panels,
                     const Layout& l, SnapshotReport& r) {
    int bad = 0;
    std::string first_bad;
    for (int y = 2; y < img.height; y += 6)
        for (int x = 2; x < img.width; x += 6) {
            const glm::dvec2 q(x + 0.5, y + 0.5);
            if (inPanel(panels, q, 2.0) || anyCovers(l.sensors, q) || anyCovers(l.hand, q) ||
                anyCovers(l.objects, q) || anyCovers(l.normals, q))
                continue;
            ++r.background_points;
            if (at(img, q) != PixelClass::Background) {
                ++bad;
                if (first_bad.empty())
                    first_bad = where(q) + " is " + name(at(img, q));
            }
        }
    if (r.background_points == 0 || bad * 1000 > r.background_points * 5)
        r.failures.push_back("background: " + std::to_string(bad) + "/" +
                             std::to_string(r.background_points) +
                             " free pixels are not background; " + first_bad);
}

} // namespace

const char* name(PixelClass c) {
    switch (c) {
    case PixelClass::Background:
        return "background";
    case PixelClass::Bone:
        return "bone";
    case PixelClass::Ghost:
        return "ghost";
    case PixelClass::Free:
        return "FREE skin";
    case PixelClass::Correction:
        return "CORRECTION blue";
    case PixelClass::Contact:
        return "CONTACT green";
    case PixelClass::Object:
        return "object";
    case PixelClass::Normal:
        return "normal black";
    case PixelClass::Panel:
        return "panel";
    case PixelClass::Unknown:
        break;
    }
    return "unknown";
}

PixelClass classify(const std::uint8_t* rgba) {
    const glm::dvec3 p(rgba[0] / 255.0, rgba[1] / 255.0, rgba[2] / 255.0);
    PixelClass best = PixelClass::Unknown;
    double best_err = kTolerance;
    for (const auto& e : kPalette) {
        const glm::dvec3 c(e.rgb.r, e.rgb.g, e.rgb.b);
        const double cc = glm::dot(c, c);
        const double s = cc > 0.0 ? std::clamp(glm::dot(p, c) / cc, e.min_scale, e.max_scale) : 1.0;
        const double err = glm::length(p - s * c);
        if (err < best_err) {
            best_err = err;
            best = e.c;
        }
    }
    return best;
}

std::vector<view::Panel> panelsFromOutput(const std::string& out) {
    std::vector<view::Panel> panels;
    std::istringstream in(out);
    std::string line;
    while (std::getline(in, line)) {
        view::Panel p;
        if (std::sscanf(line.c_str(), "panel %d,%d,%d,%d", &p.x, &p.y, &p.width, &p.height) == 4)
            panels.push_back(p);
    }
    return panels;
}

SnapshotReport checkSnapshot(const view::Image& image, const view::FrameScene& scene,
                             const view::OrbitCamera& camera,
                             const std::vector<view::Panel>& panels) {
    SnapshotReport r;
    const Layout l = footprints(scene, camera, {image.width, image.height});
    checkSensors(image, scene, camera, panels, l, r);
    checkObjects(image, scene, camera, panels, l, r);
    checkBackground(image, panels, l, r);
    return r;
}

} // namespace handd::testing
