// Procedural scenes: names and parameters, triangle counts, structural invariants, determinism,
// closed meshes, and the Cornell box as the default camera sees it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>

#include "scene/camera.h"
#include "scene/effects.h"
#include "scene/obj_loader.h"
#include "scene/procedural.h"
#include "util/error.h"

namespace gt {
namespace {

#define EXPECT_CONTAINS(haystack, needle) \
    EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "in: " << (haystack)

std::string makeError(const std::string& name) {
    try {
        makeProceduralScene(name);
    } catch (const Error& e) {
        return e.what();
    }
    ADD_FAILURE() << "'" << name << "' was accepted";
    return "";
}

void expectValidScene(const Scene& s) {
    ASSERT_FALSE(s.materials.empty());
    ASSERT_FALSE(s.triangles.empty());
    ASSERT_EQ(s.materialIds.size(), s.triangles.size());
    for (size_t i = 0; i < s.triangles.size(); ++i) {
        for (int k = 0; k < 3; ++k) ASSERT_LT(s.triangles[i][k], s.vertices.size()) << "triangle " << i;
        ASSERT_LT(s.materialIds[i], s.materials.size()) << "triangle " << i;
    }
    for (const glm::vec3& v : s.vertices)
        ASSERT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z));
    const Bounds b = s.bounds();
    ASSERT_FALSE(b.empty());
    EXPECT_TRUE(std::isfinite(b.diagonal()) && b.diagonal() > 0.0f);
    const glm::vec3 l = s.lightPosition();
    EXPECT_TRUE(std::isfinite(l.x) && std::isfinite(l.y) && std::isfinite(l.z));
}

// Bit-exact comparison of the vertex data (not ==, which would call -0 == +0).
bool identical(const Scene& a, const Scene& b) {
    const size_t bytes = a.vertices.size() * sizeof(glm::vec3);
    return a.vertices.size() == b.vertices.size() &&
           std::memcmp(a.vertices.data(), b.vertices.data(), bytes) == 0 && a.triangles == b.triangles &&
           a.materialIds == b.materialIds && a.light == b.light && a.hasLight == b.hasLight &&
           std::equal(a.materials.begin(), a.materials.end(), b.materials.begin(), b.materials.end(),
                      [](const Material& x, const Material& y) {
                          return x.name == y.name && x.albedo == y.albedo;
                      });
}

// Triangles [first, last) form closed, consistently wound surfaces: every directed edge occurs
// once and its reverse occurs once.
void expectClosed(const Scene& s, size_t first, size_t last) {
    std::map<std::pair<uint32_t, uint32_t>, int> edges;
    for (size_t i = first; i < last; ++i)
        for (int k = 0; k < 3; ++k) ++edges[{s.triangles[i][k], s.triangles[i][(k + 1) % 3]}];
    size_t bad = 0;
    for (const auto& [e, n] : edges) {
        const auto rev = edges.find({e.second, e.first});
        if (n != 1 || rev == edges.end() || rev->second != 1) ++bad;
    }
    EXPECT_EQ(bad, 0u) << "of " << edges.size() << " directed edges";
}

// Signed volume of triangles [first, last) (positive when wound counter-clockwise from outside).
double signedVolume(const Scene& s, size_t first, size_t last) {
    double v = 0.0;
    for (size_t i = first; i < last; ++i) {
        const glm::dvec3 a(s.vertices[s.triangles[i].x]), b(s.vertices[s.triangles[i].y]),
            c(s.vertices[s.triangles[i].z]);
        v += glm::dot(a, glm::cross(b, c)) / 6.0;
    }
    return v;
}

// Nearest hit along a ray (Moller-Trumbore, double precision), brute force.
std::optional<size_t> firstHit(const Scene& s, glm::dvec3 o, glm::dvec3 d) {
    std::optional<size_t> best;
    double bestT = 1e300;
    for (size_t i = 0; i < s.triangles.size(); ++i) {
        const glm::dvec3 a(s.vertices[s.triangles[i].x]), b(s.vertices[s.triangles[i].y]),
            c(s.vertices[s.triangles[i].z]);
        const glm::dvec3 e1 = b - a, e2 = c - a, p = glm::cross(d, e2);
        const double det = glm::dot(e1, p);
        if (std::fabs(det) < 1e-12) continue;
        const glm::dvec3 tv = o - a;
        const double u = glm::dot(tv, p) / det;
        if (u < 0.0 || u > 1.0) continue;
        const glm::dvec3 q = glm::cross(tv, e1);
        const double v = glm::dot(d, q) / det;
        if (v < 0.0 || u + v > 1.0) continue;
        const double t = glm::dot(e2, q) / det;
        if (t > 1e-9 && t < bestT) bestT = t, best = i;
    }
    return best;
}

// ---------------------------------------------------------------------------------------------
// Names.

TEST(Procedural, Names) {
    EXPECT_EQ(proceduralSceneNames(),
              (std::vector<std::string>{"cornell", "sphereflake", "teapot-stadium", "random"}));
    for (const char* yes :
         {"cornell", "sphereflake", "sphereflake:2", "teapot-stadium", "teapot-stadium:5000", "random",
          "random:5000", "random:5000:7", "random:bad"})
        EXPECT_TRUE(isProceduralScene(yes)) << yes;
    for (const char* no :
         {"", "cornell.obj", "Cornell", "cornellx", "rand", "scenes/random", ":cornell"})
        EXPECT_FALSE(isProceduralScene(no)) << no;
}

TEST(Procedural, UnknownNameListsValidNames) {
    const std::string msg = makeError("teapot");
    EXPECT_CONTAINS(msg, "'teapot'");
    for (const std::string& n : proceduralSceneNames()) EXPECT_CONTAINS(msg, n);
}

TEST(Procedural, BadParameters) {
    for (const char* bad :
         {"cornell:1", "sphereflake:9", "sphereflake:-1", "sphereflake:x", "sphereflake:1:7", "sphereflake:1:2:3", "sphereflake:1:x", "random:0",
          "random:abc", "random:", "random:10:", "random:10:-1", "random:1:2:3", "random:99999999999",
          "teapot-stadium:0", "teapot-stadium:1e3"}) {
        SCOPED_TRACE(bad);
        EXPECT_CONTAINS(makeError(bad), std::string("'") + bad + "'");
    }
}

// ---------------------------------------------------------------------------------------------
// Every scene: counts, invariants, determinism.

TEST(Procedural, TriangleCountsAndInvariants) {
    const std::map<std::string, size_t> expected = {
        {"cornell", 32},
        {"sphereflake:0", 5120 + 2},
        {"sphereflake:1", 5120 + 9 * 1280 + 2},
        {"sphereflake:2", 5120 + 9 * 1280 + 81 * 320 + 2},
        {"sphereflake", 5120 + 9 * 1280 + 81 * 320 + 729 * 80 + 2},  // 100882
        {"sphereflake:1:2", 320 + 9 * 80 + 2},                        // root icosphere level 2
        {"sphereflake:2:0", 20 + 9 * 20 + 81 * 20 + 2},               // every sphere an icosahedron
        {"sphereflake:0:6", 81920 + 2},
        {"teapot-stadium", 32768 + 164},
        {"teapot-stadium:1000", 16 * 64 + 164},  // rounded up to whole rings
        {"teapot-stadium:1", 3 * 64 + 164},
        {"random", 10000},
        {"random:5000:7", 5000},
        {"random:1", 1},
    };
    for (const auto& [name, triangles] : expected) {
        SCOPED_TRACE(name);
        const Scene s = makeProceduralScene(name);
        expectValidScene(s);
        EXPECT_EQ(s.triangleCount(), triangles);
        EXPECT_EQ(s.name, name);
    }
}

TEST(Procedural, Deterministic) {
    for (const char* name :
         {"cornell", "sphereflake:2", "teapot-stadium:4000", "random", "random:777:123456789"}) {
        SCOPED_TRACE(name);
        EXPECT_TRUE(identical(makeProceduralScene(name), makeProceduralScene(name)));
    }
    EXPECT_TRUE(identical(makeProceduralScene("random"), makeProceduralScene("random:10000:1")));
    EXPECT_FALSE(identical(makeProceduralScene("random:100:1"), makeProceduralScene("random:100:2")));
}

// ---------------------------------------------------------------------------------------------
// cornell.

TEST(Cornell, PublishedDimensionsTurnedToFacePlusZ) {
    const Scene s = makeProceduralScene("cornell");
    const Bounds b = s.bounds();
    EXPECT_NEAR(b.lo.x, 0.0f, 1e-3f);
    EXPECT_NEAR(b.lo.y, 0.0f, 1e-3f);
    EXPECT_NEAR(b.lo.z, 0.0f, 1e-3f);
    EXPECT_NEAR(b.hi.x, 556.0f, 1e-3f);
    EXPECT_NEAR(b.hi.y, 548.8f, 1e-3f);
    EXPECT_NEAR(b.hi.z, 559.2f, 1e-3f);

    auto materialNamed = [&](const std::string& n) {
        for (size_t i = 0; i < s.materials.size(); ++i)
            if (s.materials[i].name == n) return uint32_t(i);
        ADD_FAILURE() << "no material " << n;
        return uint32_t(0);
    };
    const uint32_t red = materialNamed("red"), green = materialNamed("green"),
                   light = materialNamed("light");
    EXPECT_EQ(s.materials[materialNamed("white")].albedo, glm::vec3(0.725f, 0.71f, 0.68f));
    EXPECT_EQ(s.materials[red].albedo, glm::vec3(0.63f, 0.065f, 0.05f));
    EXPECT_EQ(s.materials[green].albedo, glm::vec3(0.14f, 0.45f, 0.091f));
    EXPECT_EQ(s.materials[light].albedo, glm::vec3(1.0f));

    size_t redTris = 0, greenTris = 0, lightTris = 0, backTris = 0;
    for (size_t i = 0; i < s.triangles.size(); ++i) {
        float minZ = 1e9f, maxZ = -1e9f, minX = 1e9f, maxX = -1e9f;
        for (int k = 0; k < 3; ++k) {
            const glm::vec3 v = s.vertices[s.triangles[i][k]];
            minZ = std::min(minZ, v.z), maxZ = std::max(maxZ, v.z);
            minX = std::min(minX, v.x), maxX = std::max(maxX, v.x);
        }
        // Nothing closes the front (max z): the box is open toward +Z.
        EXPECT_LT(minZ, b.hi.z - 1.0f) << "triangle " << i << " covers the front";
        if (maxZ < 1.0f) ++backTris;  // the back wall, now at z = 0
        if (s.materialIds[i] == red) {
            ++redTris;
            EXPECT_LT(maxX, 10.0f);  // red: small x, the viewer's left
        }
        if (s.materialIds[i] == green) {
            ++greenTris;
            EXPECT_GT(minX, 545.0f);
        }
        if (s.materialIds[i] == light) {
            ++lightTris;
            const glm::vec3 a = s.vertices[s.triangles[i].x], bb = s.vertices[s.triangles[i].y],
                            c = s.vertices[s.triangles[i].z];
            EXPECT_FLOAT_EQ(a.y, 548.0f);                  // 0.8 mm below the ceiling
            EXPECT_LT(glm::cross(bb - a, c - a).y, 0.0f);  // faces down, into the box
        }
    }
    EXPECT_EQ(redTris, 2u);
    EXPECT_EQ(greenTris, 2u);
    EXPECT_EQ(lightTris, 2u);
    EXPECT_EQ(backTris, 2u);

}

// The box is lit by its ceiling lamp: the lamp quad's material emits, to its front (down into
// the box) only, and there is no other light, so the scene calls for soft shadows and emission.
// cornell:point is the same box with one point light 10 mm under the lamp's centre and a lamp
// that does not glow.
TEST(Cornell, LitByItsCeilingLampOrAPointUnderIt) {
    const Scene s = makeProceduralScene("cornell");
    EXPECT_TRUE(s.lights.empty());
    EXPECT_FALSE(s.hasLight);
    EXPECT_FALSE(s.lightFollowsCamera);
    EXPECT_TRUE(s.effectiveLights().empty());
    double lampArea = 0.0;
    for (size_t i = 0; i < s.triangles.size(); ++i) {
        const Material& m = s.materials[s.materialIds[i]];
        if (m.name != "light") continue;
        EXPECT_TRUE(m.emits());
        EXPECT_TRUE(m.emitsFrontOnly);
        lampArea += s.emissiveArea(i);
    }
    EXPECT_NEAR(lampArea, 130.0 * 105.0, 1e-2);
    EXPECT_TRUE(s.emitsLight());
    EXPECT_TRUE(sceneEffects(s).softShadows);
    EXPECT_TRUE(sceneEffects(s).emission);

    const Scene p = makeProceduralScene("cornell:point");
    EXPECT_TRUE(p.lights.empty());
    ASSERT_TRUE(p.hasLight);
    EXPECT_NEAR(p.light.x, 278.0f, 1e-3f);
    EXPECT_NEAR(p.light.y, 538.0f, 1e-3f);
    EXPECT_NEAR(p.light.z, 279.7f, 1e-3f);
    EXPECT_FALSE(sceneEffects(p).softShadows);
    EXPECT_FALSE(p.emitsLight());
    EXPECT_EQ(p.triangles, s.triangles);
    EXPECT_EQ(p.vertices, s.vertices);

    EXPECT_NE(makeError("cornell:spot").find("the only variant is 'point'"), std::string::npos);
    EXPECT_NE(makeError("cornell:point:2").find("too many parameters"), std::string::npos);
}

// What the default camera sees: red on the left, green on the right, white in the middle.
TEST(Cornell, DefaultCameraSeesRedLeftGreenRight) {
    const Scene s = makeProceduralScene("cornell");
    const uint32_t W = 64, H = 64;
    const Camera cam = Camera::defaultFor(s.bounds(), W, H);
    const Camera::Basis basis = cam.basis(W, H);
    auto seen = [&](uint32_t x, uint32_t y) -> std::string {
        const auto hit = firstHit(s, cam.eye, cam.direction(basis, x, y, W, H));
        return hit ? s.materials[s.materialIds[*hit]].name : "nothing";
    };
    EXPECT_EQ(seen(14, 32), "red");
    EXPECT_EQ(seen(49, 32), "green");
    EXPECT_EQ(seen(32, 20), "white");
    EXPECT_EQ(seen(32, 50), "white");  // floor or block
    EXPECT_EQ(seen(32, 15), "light");  // looking up at the ceiling light
    EXPECT_EQ(seen(1, 1), "nothing");  // the box fits inside the view
}

// The same box as ../shared/assets/cornell_box.obj (the published data, unturned), triangle by
// triangle, when that file is present.
TEST(Cornell, MatchesSharedCornellBoxObj) {
    const std::string path = std::string(GT_SHARED_ASSETS) + "/cornell_box.obj";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is missing";
    const Scene obj = loadObj(path);
    const Scene s = makeProceduralScene("cornell");
    ASSERT_EQ(obj.triangles.size(), s.triangles.size());
    for (size_t i = 0; i < s.triangles.size(); ++i) {
        EXPECT_EQ(obj.materials[obj.materialIds[i]].name, s.materials[s.materialIds[i]].name)
            << "triangle " << i;
        for (int k = 0; k < 3; ++k) {
            const glm::vec3 p = obj.vertices[obj.triangles[i][k]];
            const glm::vec3 turned(556.0f - p.x, p.y, 559.2f - p.z);
            const glm::vec3 q = s.vertices[s.triangles[i][k]];
            EXPECT_NEAR(glm::length(turned - q), 0.0f, 1e-3f) << "triangle " << i << " corner " << k;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// sphereflake.

TEST(Sphereflake, SpheresAreClosedAndOutward) {
    const Scene s = makeProceduralScene("sphereflake:1");
    const size_t spheres = s.triangles.size() - 2;  // the ground quad is last
    expectClosed(s, 0, spheres);
    // Root sphere (the first 5120 triangles): radius 1 at the origin, positive volume close to
    // 4/3 pi.
    const double v = signedVolume(s, 0, 5120);
    EXPECT_GT(v, 0.99 * 4.0 / 3.0 * M_PI);
    EXPECT_LT(v, 4.0 / 3.0 * M_PI);
    for (size_t i = 0; i < 5120; ++i)
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(glm::length(s.vertices[s.triangles[i][k]]), 1.0f, 1e-5f);
}

TEST(Sphereflake, ChildrenTouchTheirParentAndGroundIsBelow) {
    const Scene s = makeProceduralScene("sphereflake:1");
    // Children: 9 blocks of 1280 triangles after the root; each block's vertex centroid is its
    // centre, 4/3 from the origin, and its radius 1/3.
    for (int c = 0; c < 9; ++c) {
        glm::dvec3 centre(0.0);
        const size_t first = 5120 + size_t(c) * 1280;
        for (size_t i = first; i < first + 1280; ++i) centre += glm::dvec3(s.vertices[s.triangles[i].x]);
        centre /= 1280.0;
        EXPECT_NEAR(glm::length(centre), 4.0 / 3.0, 1e-2) << "child " << c;
        EXPECT_GE(centre.y, -1e-6) << "children sit on the equator or above";
    }
    const Bounds b = s.bounds();
    EXPECT_FLOAT_EQ(b.lo.y, -1.0f);  // ground plane, touching the root's bottom
    const Scene deep = makeProceduralScene("sphereflake");
    EXPECT_FLOAT_EQ(deep.bounds().lo.y, -1.0f);
    EXPECT_LT(deep.bounds().hi.y, 2.0f);
    expectClosed(deep, 0, deep.triangles.size() - 2);
}

// ---------------------------------------------------------------------------------------------
// teapot-stadium.

TEST(TeapotStadium, DenseSmallObjectInHugeSparseRoom) {
    const Scene s = makeProceduralScene("teapot-stadium");
    const size_t object = 32768;
    expectClosed(s, 0, object);
    EXPECT_GT(signedVolume(s, 0, object), 0.0);  // wound outward

    Bounds knot;
    for (size_t i = 0; i < object; ++i)
        for (int k = 0; k < 3; ++k) knot.extend(s.vertices[s.triangles[i][k]]);
    const glm::vec3 e = knot.extent();
    EXPECT_GT(std::max(e.x, e.y), 0.9f);
    EXPECT_LT(std::max({e.x, e.y, e.z}), 1.1f);
    EXPECT_GT(knot.lo.y, 0.0f);  // above the floor

    const Bounds all = s.bounds();
    EXPECT_NEAR(all.extent().x, 1000.0f, 1e-3f);
    EXPECT_NEAR(all.extent().z, 1000.0f, 1e-3f);
    EXPECT_EQ(s.triangles.size() - object, 164u);

    // The light is near the object, above and in front of it (toward the +Z camera).
    ASSERT_TRUE(s.hasLight);
    const glm::vec3 toLight = glm::vec3(s.light) - knot.center();
    EXPECT_LT(glm::length(toLight), 10.0f);
    EXPECT_GT(toLight.y, 1.0f);
    EXPECT_GT(toLight.z, 1.0f);
    // ... and nothing blocks the light from the front of the knot.
    const glm::dvec3 front = glm::dvec3(knot.center()) + glm::dvec3(0.0, 0.0, 0.5 * e.z + 0.01);
    const auto blocker = firstHit(s, front, glm::normalize(glm::dvec3(s.light) - front));
    EXPECT_FALSE(blocker.has_value());
}

// ---------------------------------------------------------------------------------------------
// random.

TEST(Random, SmallTrianglesInTheUnitCube) {
    const Scene s = makeProceduralScene("random");
    for (const glm::vec3& v : s.vertices)
        for (int k = 0; k < 3; ++k) ASSERT_TRUE(v[k] >= 0.0f && v[k] <= 1.0f);
    const float q = 1.0f / 65536.0f;
    for (const glm::uvec3& t : s.triangles)
        for (int k = 0; k < 3; ++k) {
            const float len = glm::length(s.vertices[t[k]] - s.vertices[t[(k + 1) % 3]]);
            ASSERT_GE(len, 0.02f - q);
            ASSERT_LE(len, 0.1f + q);
        }
    // All four materials in use.
    std::vector<int> used(s.materials.size());
    for (uint32_t m : s.materialIds) used[m] = 1;
    EXPECT_EQ(std::count(used.begin(), used.end(), 1), 4);
}

// The generator uses integer arithmetic only, so its output is pinned: any change here changes
// the benchmark scene on every platform.
TEST(Random, PinnedOutput) {
    const Scene s = makeProceduralScene("random");
    uint64_t h = 1469598103934665603ull;  // FNV-1a over the vertex bits, indices and materials
    auto mix = [&](const void* p, size_t n) {
        for (size_t i = 0; i < n; ++i) h = (h ^ static_cast<const uint8_t*>(p)[i]) * 1099511628211ull;
    };
    mix(s.vertices.data(), s.vertices.size() * sizeof(glm::vec3));
    mix(s.triangles.data(), s.triangles.size() * sizeof(glm::uvec3));
    mix(s.materialIds.data(), s.materialIds.size() * sizeof(uint32_t));
    EXPECT_EQ(h, 10940547117720157630ull)
        << "first vertex " << s.vertices[0].x << " " << s.vertices[0].y << " " << s.vertices[0].z;
}

}  // namespace
}  // namespace gt
