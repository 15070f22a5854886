#include "scene/procedural.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>

#include "scene/normals.h"
#include "util/error.h"

// The procedural scenes. Every generator is a pure function of its parameters; "random" also
// avoids libm and platform-dependent float arithmetic so that it is bit-identical everywhere.

namespace gt {

namespace {

constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------------------------------
// Mesh building.

struct MeshBuilder {
    Scene& scene;

    uint32_t material(const std::string& name, glm::vec3 albedo) {
        scene.materials.push_back(Material{name, albedo});
        return uint32_t(scene.materials.size() - 1);
    }
    uint32_t vertex(glm::vec3 p) {
        scene.vertices.push_back(p);
        return uint32_t(scene.vertices.size() - 1);
    }
    void triangle(uint32_t a, uint32_t b, uint32_t c, uint32_t m) {
        scene.triangles.emplace_back(a, b, c);
        scene.materialIds.push_back(m);
    }
    // Planar quad a-b-c-d as triangles (a, b, c) and (a, c, d), sharing its four vertices.
    void quad(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, uint32_t m) {
        const uint32_t ia = vertex(a), ib = vertex(b), ic = vertex(c), id = vertex(d);
        triangle(ia, ib, ic, m);
        triangle(ia, ic, id, m);
    }
    // Closed axis-aligned box: 8 shared corners, 12 triangles wound counter-clockwise as seen
    // from outside.
    void box(glm::vec3 lo, glm::vec3 hi, uint32_t m) {
        uint32_t c[8];
        for (int i = 0; i < 8; ++i)
            c[i] = vertex({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
        // Corner index bits: 1 = +x, 2 = +y, 4 = +z.
        static const int faces[6][4] = {
            {0, 4, 6, 2},  // -x
            {1, 3, 7, 5},  // +x
            {0, 1, 5, 4},  // -y
            {2, 6, 7, 3},  // +y
            {0, 2, 3, 1},  // -z
            {4, 5, 7, 6},  // +z
        };
        for (const auto& f : faces) {
            triangle(c[f[0]], c[f[1]], c[f[2]], m);
            triangle(c[f[0]], c[f[2]], c[f[3]], m);
        }
    }
};

// ---------------------------------------------------------------------------------------------
// Scene names: "base[:p1[:p2]]".

struct SceneName {
    std::string full, base;
    std::vector<std::string> params;
};

SceneName splitName(const std::string& name) {
    SceneName n;
    n.full = name;
    size_t colon = name.find(':');
    n.base = name.substr(0, colon);
    while (colon != std::string::npos) {
        const size_t next = name.find(':', colon + 1);
        n.params.push_back(
            name.substr(colon + 1, next == std::string::npos ? std::string::npos : next - colon - 1));
        colon = next;
    }
    return n;
}

void checkParamCount(const SceneName& n, size_t maxParams, const char* usage) {
    if (n.params.size() > maxParams)
        throw Error("procedural scene '" + n.full + "': too many parameters (usage: " + usage + ")");
}

// Parameter i as a whole number in [lo, hi], or `def` where it is absent.
uint64_t param(const SceneName& n, size_t i, const char* what, uint64_t def, uint64_t lo, uint64_t hi) {
    if (i >= n.params.size()) return def;
    const std::string& s = n.params[i];
    uint64_t v = 0;
    const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size() || v < lo || v > hi)
        throw Error("procedural scene '" + n.full + "': " + what + " must be a whole number from " +
                    std::to_string(lo) + " to " + std::to_string(hi) + ", got '" + s + "'");
    return v;
}

// ---------------------------------------------------------------------------------------------
// cornell: the Cornell Program of Computer Graphics "Cornell Box data" (mm). The corner lists
// are the published ones; two deliberate changes:
//   - the light quad is lowered from the ceiling plane (y = 548.8) to y = 548.0, so that the
//     two coplanar surfaces do not fight;
//   - everything is turned 180 degrees about the box's vertical centre line
//     (x -> 556 - x, z -> 559.2 - z), so that the open side faces +Z, where the default camera
//     is. The red wall then sits at small x, on the viewer's left.
// It is lit by its ceiling lamp: the lamp quad emits (kCornellLamp, to its front only, down
// into the box: the ceiling 0.8 mm above it gets none), so it is sampled as an area light (soft
// shadows) and seen bright where a ray meets it. "cornell:point" puts one point light 10 mm
// below the lamp's centre instead and the lamp does not glow: the hard-shadow box the
// shadow-ray tests and the golden image cornell.png use.

// The lamp's radiance: a warm white bright enough that the floor under it is lit about as a
// point light of intensity 1 lights it (irradiance falls off from there as the lamp's solid
// angle shrinks).
constexpr glm::vec3 kCornellLamp{75.0f, 68.0f, 56.0f};

Scene makeCornell(const SceneName& n) {
    checkParamCount(n, 1, "cornell[:point]");
    if (n.params.size() == 1 && n.params[0] != "point")
        throw Error("procedural scene '" + n.full + "': the only variant is 'point' (usage: cornell[:point])");
    const bool pointLight = n.params.size() == 1;
    Scene scene;
    MeshBuilder mb{scene};
    const uint32_t white = mb.material("white", {0.725f, 0.71f, 0.68f});
    const uint32_t red = mb.material("red", {0.63f, 0.065f, 0.05f});
    const uint32_t green = mb.material("green", {0.14f, 0.45f, 0.091f});
    const uint32_t light = mb.material("light", {1.0f, 1.0f, 1.0f});
    if (!pointLight) {
        scene.materials[light].emission = kCornellLamp;
        scene.materials[light].emitsFrontOnly = true;
    }

    auto turn = [](glm::dvec3 p) {
        return glm::vec3(float(556.0 - p.x), float(p.y), float(559.2 - p.z));
    };
    auto quad = [&](glm::dvec3 a, glm::dvec3 b, glm::dvec3 c, glm::dvec3 d, uint32_t m) {
        mb.quad(turn(a), turn(b), turn(c), turn(d), m);
    };

    // Floor, light, ceiling, back wall (the order of the published data).
    constexpr double lightY = 548.8 - 0.8;
    quad({552.8, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 559.2}, {549.6, 0.0, 559.2}, white);
    quad({343.0, lightY, 227.0}, {343.0, lightY, 332.0}, {213.0, lightY, 332.0}, {213.0, lightY, 227.0},
         light);
    quad({556.0, 548.8, 0.0}, {556.0, 548.8, 559.2}, {0.0, 548.8, 559.2}, {0.0, 548.8, 0.0}, white);
    quad({549.6, 0.0, 559.2}, {0.0, 0.0, 559.2}, {0.0, 548.8, 559.2}, {556.0, 548.8, 559.2}, white);
    // Right wall (green) and left wall (red), as seen from the published camera.
    quad({0.0, 0.0, 559.2}, {0.0, 0.0, 0.0}, {0.0, 548.8, 0.0}, {0.0, 548.8, 559.2}, green);
    quad({552.8, 0.0, 0.0}, {549.6, 0.0, 559.2}, {556.0, 548.8, 559.2}, {556.0, 548.8, 0.0}, red);
    // Short block: top and four sides.
    quad({130.0, 165.0, 65.0}, {82.0, 165.0, 225.0}, {240.0, 165.0, 272.0}, {290.0, 165.0, 114.0},
         white);
    quad({290.0, 0.0, 114.0}, {290.0, 165.0, 114.0}, {240.0, 165.0, 272.0}, {240.0, 0.0, 272.0}, white);
    quad({130.0, 0.0, 65.0}, {130.0, 165.0, 65.0}, {290.0, 165.0, 114.0}, {290.0, 0.0, 114.0}, white);
    quad({82.0, 0.0, 225.0}, {82.0, 165.0, 225.0}, {130.0, 165.0, 65.0}, {130.0, 0.0, 65.0}, white);
    quad({240.0, 0.0, 272.0}, {240.0, 165.0, 272.0}, {82.0, 165.0, 225.0}, {82.0, 0.0, 225.0}, white);
    // Tall block: top and four sides.
    quad({423.0, 330.0, 247.0}, {265.0, 330.0, 296.0}, {314.0, 330.0, 456.0}, {472.0, 330.0, 406.0},
         white);
    quad({423.0, 0.0, 247.0}, {423.0, 330.0, 247.0}, {472.0, 330.0, 406.0}, {472.0, 0.0, 406.0}, white);
    quad({472.0, 0.0, 406.0}, {472.0, 330.0, 406.0}, {314.0, 330.0, 456.0}, {314.0, 0.0, 456.0}, white);
    quad({314.0, 0.0, 456.0}, {314.0, 330.0, 456.0}, {265.0, 330.0, 296.0}, {265.0, 0.0, 296.0}, white);
    quad({265.0, 0.0, 296.0}, {265.0, 330.0, 296.0}, {423.0, 330.0, 247.0}, {423.0, 0.0, 247.0}, white);

    // Point light 10 mm below the centre of the light quad; the lamp-lit box has no light but
    // its emitting triangles (Scene::effectiveLights).
    scene.hasLight = pointLight;
    if (pointLight) scene.light = turn({(343.0 + 213.0) / 2, lightY - 10.0, (227.0 + 332.0) / 2});
    return scene;
}

// ---------------------------------------------------------------------------------------------
// Watertight unit spheres: icosahedron, each level splitting every triangle into four, new
// vertices pushed out to the sphere. Edge midpoints are shared through a cache, so the mesh is
// closed. Triangles are wound counter-clockwise seen from outside.

struct UnitMesh {
    std::vector<glm::dvec3> vertices;
    std::vector<glm::uvec3> triangles;
};

UnitMesh makeIcosphere(int subdivisions) {
    UnitMesh m;
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    const double base[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (const auto& p : base) m.vertices.push_back(glm::normalize(glm::dvec3(p[0], p[1], p[2])));
    const unsigned faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                   {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                   {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                   {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    for (const auto& f : faces) {
        // Orient each face outward (normal along its centroid) rather than trusting the table.
        const glm::dvec3 a = m.vertices[f[0]], b = m.vertices[f[1]], c = m.vertices[f[2]];
        const bool outward = glm::dot(glm::cross(b - a, c - a), a + b + c) > 0.0;
        m.triangles.emplace_back(f[0], outward ? f[1] : f[2], outward ? f[2] : f[1]);
    }
    for (int level = 0; level < subdivisions; ++level) {
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> midpoints;
        auto mid = [&](uint32_t a, uint32_t b) {
            const auto key = std::minmax(a, b);
            const auto it = midpoints.find(key);
            if (it != midpoints.end()) return it->second;
            m.vertices.push_back(glm::normalize(m.vertices[a] + m.vertices[b]));
            const uint32_t i = uint32_t(m.vertices.size() - 1);
            midpoints.emplace(key, i);
            return i;
        };
        std::vector<glm::uvec3> next;
        next.reserve(m.triangles.size() * 4);
        for (const glm::uvec3& tri : m.triangles) {
            const uint32_t ab = mid(tri.x, tri.y), bc = mid(tri.y, tri.z), ca = mid(tri.z, tri.x);
            next.emplace_back(tri.x, ab, ca);
            next.emplace_back(tri.y, bc, ab);
            next.emplace_back(tri.z, ca, bc);
            next.emplace_back(ab, bc, ca);
        }
        m.triangles = std::move(next);
    }
    return m;
}

void addSphere(MeshBuilder& mb, const UnitMesh& unit, glm::dvec3 centre, double radius, uint32_t m) {
    const uint32_t base = uint32_t(mb.scene.vertices.size());
    for (const glm::dvec3& v : unit.vertices) mb.vertex(glm::vec3(centre + radius * v));
    for (const glm::uvec3& t : unit.triangles) mb.triangle(base + t.x, base + t.y, base + t.z, m);
}

// ---------------------------------------------------------------------------------------------
// sphereflake[:depth]: Haines' SPD "balls" arrangement. A sphere carries 9 spheres of 1/3 its
// radius touching its surface: 6 around its equator at 60 degree steps and 3 at 120 degree
// steps on its upper hemisphere (60 degrees above the equator, halfway between equator
// neighbours); every child's "up" points away from its parent. Depth d gives
// 1 + 9 + ... + 9^d spheres; larger spheres are tessellated more finely (icosphere level
// detail - recursion level, at least 0; detail = the root's level, default 4, the second
// parameter: sphereflake:3:5). The root (radius 1, at the origin, up = +Y) rests on a square
// ground of two triangles at y = -1.

constexpr int kMaxFlakeDepth = 5;
constexpr int kMaxFlakeDetail = 6;
constexpr double kFlakeTopElevation = 60.0 * kPi / 180.0;

struct FlakeContext {
    MeshBuilder& mb;
    int depth;
    int detail;                             // the root sphere's icosphere level
    UnitMesh spheres[kMaxFlakeDetail + 1];  // icosphere per subdivision level 0..detail
    uint32_t levelMaterial[kMaxFlakeDepth + 1];
};

void addFlake(FlakeContext& ctx, glm::dvec3 centre, double radius, glm::dvec3 up, glm::dvec3 side,
              int level) {
    const int subdiv = level < ctx.detail ? ctx.detail - level : 0;
    addSphere(ctx.mb, ctx.spheres[subdiv], centre, radius, ctx.levelMaterial[level]);
    if (level == ctx.depth) return;

    const glm::dvec3 front = glm::cross(side, up);  // completes the frame (side, up, front)
    const double childRadius = radius / 3.0;
    auto child = [&](glm::dvec3 dir) {
        // Child frame: up = outward direction; side = our up made perpendicular to it, which
        // is never parallel to dir for these directions.
        const glm::dvec3 childSide = glm::normalize(up - glm::dot(up, dir) * dir);
        addFlake(ctx, centre + (radius + childRadius) * dir, childRadius, dir, childSide, level + 1);
    };
    for (int i = 0; i < 6; ++i) {
        const double a = i * kPi / 3.0;
        child(std::cos(a) * side + std::sin(a) * front);
    }
    for (int i = 0; i < 3; ++i) {
        const double a = kPi / 6.0 + i * 2.0 * kPi / 3.0;
        const double c = std::cos(kFlakeTopElevation), s = std::sin(kFlakeTopElevation);
        child(c * (std::cos(a) * side + std::sin(a) * front) + s * up);
    }
}

Scene makeSphereflake(const SceneName& n) {
    checkParamCount(n, 2, "sphereflake[:depth[:detail]]");
    const int depth = int(param(n, 0, "depth", 3, 0, kMaxFlakeDepth));
    const int detail = int(param(n, 1, "detail", 4, 0, kMaxFlakeDetail));

    Scene scene;
    MeshBuilder mb{scene};
    const uint32_t ground = mb.material("ground", {0.55f, 0.55f, 0.55f});
    FlakeContext ctx{mb, depth, detail, {}, {}};
    for (int s = 0; s <= detail; ++s) ctx.spheres[s] = makeIcosphere(s);
    static const glm::vec3 palette[kMaxFlakeDepth + 1] = {{0.85f, 0.65f, 0.30f}, {0.30f, 0.55f, 0.85f},
                                                          {0.85f, 0.35f, 0.30f}, {0.40f, 0.75f, 0.40f},
                                                          {0.80f, 0.80f, 0.80f}, {0.65f, 0.45f, 0.80f}};
    for (int l = 0; l <= depth; ++l)
        ctx.levelMaterial[l] = mb.material("flake-level-" + std::to_string(l), palette[l]);

    addFlake(ctx, {0.0, 0.0, 0.0}, 1.0, {0.0, 1.0, 0.0}, {1.0, 0.0, 0.0}, 0);

    // Ground square under the flake (which reaches less than 2 from its centre).
    const float g = 3.0f, y = -1.0f;
    mb.quad({-g, y, -g}, {-g, y, g}, {g, y, g}, {g, y, -g}, ground);
    return scene;  // lit by Scene::defaultLight()
}

// ---------------------------------------------------------------------------------------------
// teapot-stadium[:n]: the "teapot in a stadium" case for uniform grids. The dense object is a
// (2,3) torus knot tube about 1 unit across, n triangles (default 32768; rounded up to a
// multiple of 64), floating above the middle of a 1000 x 1000 arena: floor, three 600-high
// walls (open toward +Z and on top, so the default camera sees in), three stepped tiers of stands
// along each wall and four 700-high floodlight masts, 164 triangles in all. The point light is a few
// units above and in front of the knot.

constexpr uint32_t kKnotRadialSegments = 32;

void addTorusKnot(MeshBuilder& mb, uint32_t segments, glm::dvec3 centre, double size, uint32_t m) {
    const int p = 2, q = 3;
    const double tube = 0.3;  // the strands of this curve stay more than 0.8 apart
    const double scale = size / (2.0 * (1.5 + tube));
    auto curve = [&](double u) {
        const double r = 0.5 * (2.0 + std::cos(q * u));
        return glm::dvec3(r * std::cos(p * u), r * std::sin(p * u), 0.5 * std::sin(q * u));
    };
    // Ring i of V vertices around the curve point at u_i; the frame follows the curve (tangent
    // T, and N, B from T and the position, as for three.js's TorusKnotGeometry).
    const uint32_t base = uint32_t(mb.scene.vertices.size());
    const uint32_t V = kKnotRadialSegments;
    for (uint32_t i = 0; i < segments; ++i) {
        const double u = 2.0 * kPi * double(i) / double(segments);
        const glm::dvec3 p1 = curve(u), p2 = curve(u + 1e-3);
        const glm::dvec3 T = p2 - p1;
        const glm::dvec3 B = glm::normalize(glm::cross(T, p2 + p1));
        const glm::dvec3 N = glm::normalize(glm::cross(B, T));
        for (uint32_t j = 0; j < V; ++j) {
            const double a = 2.0 * kPi * double(j) / double(V);
            const glm::dvec3 pos = p1 + tube * (std::cos(a) * N + std::sin(a) * B);
            mb.vertex(glm::vec3(centre + scale * pos));
        }
    }
    // Quads between consecutive rings, wrapping in both directions (closed surface).
    for (uint32_t i = 0; i < segments; ++i) {
        const uint32_t i1 = (i + 1) % segments;
        for (uint32_t j = 0; j < V; ++j) {
            const uint32_t j1 = (j + 1) % V;
            const uint32_t a = base + i * V + j, b = base + i1 * V + j;
            const uint32_t c = base + i1 * V + j1, d = base + i * V + j1;
            mb.triangle(a, d, b, m);
            mb.triangle(b, d, c, m);
        }
    }
}

Scene makeTeapotStadium(const SceneName& n) {
    checkParamCount(n, 1, "teapot-stadium[:n]");
    const uint64_t target = param(n, 0, "n (object triangles)", 32768, 1, 8000000);
    const uint32_t segments = uint32_t(
        std::max<uint64_t>(3, (target + 2 * kKnotRadialSegments - 1) / (2 * kKnotRadialSegments)));
    Scene scene;
    MeshBuilder mb{scene};
    const uint32_t object = mb.material("knot", {0.90f, 0.55f, 0.20f});
    const uint32_t turf = mb.material("turf", {0.25f, 0.50f, 0.22f});
    const uint32_t concrete = mb.material("concrete", {0.60f, 0.60f, 0.58f});
    const uint32_t seats = mb.material("stands", {0.45f, 0.50f, 0.65f});
    const uint32_t steel = mb.material("masts", {0.35f, 0.35f, 0.38f});

    const glm::dvec3 centre(0.0, 0.8, 0.0);
    addTorusKnot(mb, segments, centre, 1.0, object);

    // Arena: floor and three walls facing inward.
    const float h = 500.0f, H = 600.0f;
    mb.quad({-h, 0, -h}, {-h, 0, h}, {h, 0, h}, {h, 0, -h}, turf);
    mb.quad({-h, 0, -h}, {h, 0, -h}, {h, H, -h}, {-h, H, -h}, concrete);  // back (z = -h)
    mb.quad({-h, 0, h}, {-h, 0, -h}, {-h, H, -h}, {-h, H, h}, concrete);  // left (x = -h)
    mb.quad({h, 0, -h}, {h, 0, h}, {h, H, h}, {h, H, -h}, concrete);      // right (x = +h)

    // Stands: tier k is the strip 50k..50(k+1) out from its wall, 40(3 - k) high, its ends
    // staggered, so no two visible faces are coplanar neighbours (no exact ties between them).
    for (int k = 0; k < 3; ++k) {
        const float d0 = 50.0f * k, d1 = 50.0f * (k + 1), top = 40.0f * (3 - k);
        const float end = h - 100.0f - 7.0f * k;  // staggered ends: no coplanar neighbours
        mb.box({-h + 3.0f * k, 0, -h + d0}, {h - 3.0f * k, top, -h + d1}, seats);  // back
        mb.box({-h + d0, 0, -h + 150.0f}, {-h + d1, top, end}, seats);              // left
        mb.box({h - d1, 0, -h + 150.0f}, {h - d0, top, end}, seats);                // right
    }
    // Floodlight masts near the corners.
    for (int sx = -1; sx <= 1; sx += 2)
        for (int sz = -1; sz <= 1; sz += 2) {
            const glm::vec3 c(sx * (h - 30.0f), 0.0f, sz * (h - 30.0f));
            mb.box(c - glm::vec3(6.0f, 0.0f, 6.0f), c + glm::vec3(6.0f, 700.0f, 6.0f), steel);
        }

    scene.hasLight = true;
    scene.light = glm::vec3(centre + glm::dvec3(0.0, 3.2, 3.0));
    return scene;
}

// ---------------------------------------------------------------------------------------------
// random[:count[:seed]]: small random triangles in the unit cube. Everything is integer
// arithmetic on a 2^-16 lattice (PCG32 draws, integer rejection tests), converted to float
// exactly at the end, so the scene is identical on every platform and compiler.

class Pcg32 {
public:
    explicit Pcg32(uint64_t seed, uint64_t stream = 0x5851F42D4C957F2Dull) {
        inc_ = (stream << 1u) | 1u;
        next();
        state_ += seed;
        next();
    }
    uint32_t next() {
        const uint64_t old = state_;
        state_ = old * 6364136223846793005ull + inc_;
        const uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
        const uint32_t rot = uint32_t(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    }
    // Integer in [lo, hi], by multiply-shift (deterministic; the bias is negligible here).
    int64_t range(int64_t lo, int64_t hi) {
        const uint64_t span = uint64_t(hi - lo + 1);
        return lo + int64_t((uint64_t(next()) * span) >> 32);
    }

private:
    uint64_t state_ = 0, inc_ = 0;
};

Scene makeRandom(const SceneName& n) {
    checkParamCount(n, 2, "random[:count[:seed]]");
    const uint64_t count = param(n, 0, "count", 10000, 1, 20000000);
    const uint64_t seed = param(n, 1, "seed", 1, 0, UINT64_MAX);

    Scene scene;
    MeshBuilder mb{scene};
    static const glm::vec3 palette[4] = {
        {0.80f, 0.30f, 0.25f}, {0.25f, 0.60f, 0.80f}, {0.85f, 0.75f, 0.30f}, {0.45f, 0.75f, 0.40f}};
    for (int i = 0; i < 4; ++i) mb.material("random-" + std::to_string(i), palette[i]);

    // Lattice units: 1.0 = 65536. Edges must be 0.02..0.1 long and the triangle not a sliver
    // (twice its area at least 1/5 of its longest edge squared).
    constexpr int64_t kUnit = 65536, kReach = 4096;
    constexpr int64_t kMinEdge = 1311, kMaxEdge = 6553;  // 0.02 and 0.1
    using I3 = int64_t[3];
    auto len2 = [](const I3& a) { return a[0] * a[0] + a[1] * a[1] + a[2] * a[2]; };
    Pcg32 rng(seed);
    scene.vertices.reserve(3 * count);
    scene.triangles.reserve(count);
    scene.materialIds.reserve(count);
    for (uint64_t t = 0; t < count; ++t) {
        I3 d1, d2, d3;
        for (int attempt = 0;; ++attempt) {
            for (int k = 0; k < 3; ++k) d1[k] = rng.range(-kReach, kReach);
            for (int k = 0; k < 3; ++k) d2[k] = rng.range(-kReach, kReach);
            for (int k = 0; k < 3; ++k) d3[k] = d2[k] - d1[k];
            const int64_t e1 = len2(d1), e2 = len2(d2), e3 = len2(d3);
            const int64_t lo = kMinEdge * kMinEdge, hi = kMaxEdge * kMaxEdge;
            const int64_t emax = std::max({e1, e2, e3});
            const I3 cr = {d1[1] * d2[2] - d1[2] * d2[1], d1[2] * d2[0] - d1[0] * d2[2],
                           d1[0] * d2[1] - d1[1] * d2[0]};
            const bool ok = std::min({e1, e2, e3}) >= lo && emax <= hi && 25 * len2(cr) >= emax * emax;
            if (ok) break;
            if (attempt == 1000) {  // practically unreachable; keeps the loop bounded
                d1[0] = 3000, d1[1] = 0, d1[2] = 0;
                d2[0] = 1500, d2[1] = 2600, d2[2] = 0;
                break;
            }
        }
        int64_t c[3];
        for (int k = 0; k < 3; ++k) c[k] = rng.range(kReach, kUnit - kReach);
        const uint32_t material = uint32_t(rng.range(0, 3));
        auto toFloat = [&](const int64_t* off) {
            return glm::vec3(float(c[0] + off[0]) / float(kUnit), float(c[1] + off[1]) / float(kUnit),
                             float(c[2] + off[2]) / float(kUnit));
        };
        const int64_t zero[3] = {0, 0, 0};
        const uint32_t a = mb.vertex(toFloat(zero)), b = mb.vertex(toFloat(d1)),
                       cc = mb.vertex(toFloat(d2));
        mb.triangle(a, b, cc, material);
    }
    return scene;  // lit by Scene::defaultLight()
}

}  // namespace

std::vector<std::string> proceduralSceneNames() {
    return {"cornell", "sphereflake", "teapot-stadium", "random"};
}

bool isProceduralScene(const std::string& name) {
    const std::string base = splitName(name).base;
    for (const std::string& s : proceduralSceneNames())
        if (s == base) return true;
    return false;
}

Scene makeProceduralScene(const std::string& name) {
    const SceneName n = splitName(name);
    Scene scene;
    if (n.base == "cornell") {
        scene = makeCornell(n);
    } else if (n.base == "sphereflake") {
        scene = makeSphereflake(n);
    } else if (n.base == "teapot-stadium") {
        scene = makeTeapotStadium(n);
    } else if (n.base == "random") {
        scene = makeRandom(n);
    } else {
        throw Error("unknown scene '" + name +
                    "'; procedural scenes are: cornell[:point], sphereflake[:depth[:detail]], teapot-stadium[:n], "
                    "random[:count[:seed]]");
    }
    scene.name = name;
    scene.recentre();  // the local frame (scene.h); the generators build near the world origin, where it is 0
    // The tessellated spheres and the knot shade smooth (scene/normals.h); the Cornell box (whose
    // published quads are not all planar) and the random triangles keep their faces.
    if (n.base == "sphereflake" || n.base == "teapot-stadium") computeCornerNormals(scene);
    return scene;
}

}  // namespace gt
