// Bounded builds (docs/stability.md): the absolute byte limit of
// both builds and its message, the adaptive build's budgets, degenerate triangles that must
// not drive either grid, and a real mesh placed far from the origin.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/rng.h"

#include "accel/adaptive_grid.h"
#include "accel/grid_common.h"
#include "accel/triangle.h"
#include "accel/uniform_grid.h"
#include "scene/obj_loader.h"
#include "scene/procedural.h"
#include "scene/scene_file.h"
#include "util/error.h"
#include "util/memory.h"

namespace {

using namespace gt;
using glm::uvec3;
using glm::vec3;

// The message of a build that passed its limit: names the limit, its value and the option.
void expectLimitMessage(const std::string& what, const char* grid, uint64_t limit) {
    EXPECT_NE(what.find(grid), std::string::npos) << what;
    EXPECT_NE(what.find("would exceed the build limit of " + mebibytes(limit)), std::string::npos) << what;
    EXPECT_NE(what.find(std::to_string(limit) + " bytes"), std::string::npos) << what;
    EXPECT_NE(what.find("maxBuildBytes"), std::string::npos) << what;
}

template <typename Build>
std::string errorOf(Build&& build) {
    try {
        build();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(BuildLimit, UniformGridThrowsNamingTheLimit) {
    const Scene s = makeProceduralScene("random:20000");
    GridBuildOptions o;
    o.threads = 2;
    const UniformGrid free = buildUniformGrid(s, o);
    ASSERT_GT(free.stats.peakBuildBytes, 0u);

    // Too small for the cell arrays: refused before they are allocated.
    o.maxBuildBytes = 64 << 10;
    std::string e = errorOf([&] { buildUniformGrid(s, o); });
    ASSERT_FALSE(e.empty()) << "a 64 KiB limit should stop the build";
    expectLimitMessage(e, "uniform grid build", o.maxBuildBytes);
    EXPECT_NE(e.find("cells"), std::string::npos) << e;

    // Room for the cells but not for the references.
    o.maxBuildBytes = 8 * free.cellCount() + 4 * s.triangleCount() + 4096;
    e = errorOf([&] { buildUniformGrid(s, o); });
    ASSERT_FALSE(e.empty()) << "the references should pass the limit";
    expectLimitMessage(e, "uniform grid build", o.maxBuildBytes);
    EXPECT_NE(e.find("references"), std::string::npos) << e;

    // Exactly enough: the same grid.
    o.maxBuildBytes = free.stats.peakBuildBytes;
    const UniformGrid g = buildUniformGrid(s, o);
    EXPECT_EQ(g.cellStart, free.cellStart);
    EXPECT_EQ(g.refs, free.refs);
    EXPECT_LE(g.stats.peakBuildBytes, o.maxBuildBytes);
}

TEST(BuildLimit, AdaptiveGridThrowsNamingTheLimit) {
    const Scene s = makeProceduralScene("random:20000");
    AdaptiveBuildOptions o;
    o.threads = 2;
    const AdaptiveGrid free = buildAdaptiveGrid(s, o);
    ASSERT_TRUE(free.hasMap());

    // Too small for the triangles themselves.
    o.maxBuildBytes = 1 << 10;
    std::string e = errorOf([&] { buildAdaptiveGrid(s, o); });
    ASSERT_FALSE(e.empty());
    expectLimitMessage(e, "adaptive grid build", o.maxBuildBytes);

    // Enough to start (the triangles take about 110 bytes each), not to split everything.
    o.maxBuildBytes = 3 << 20;
    ASSERT_LT(o.maxBuildBytes, free.stats.peakBuildBytes);
    e = errorOf([&] { buildAdaptiveGrid(s, o); });
    ASSERT_FALSE(e.empty());
    expectLimitMessage(e, "adaptive grid build", o.maxBuildBytes);
    EXPECT_NE(e.find("voxels"), std::string::npos) << e;

    // What the build held at most is enough for the same grid; a little less leaves out the map
    // (optional: lookups then descend the tree) and keeps the grid otherwise.
    o.maxBuildBytes = free.stats.peakBuildBytes;
    const AdaptiveGrid g = buildAdaptiveGrid(s, o);
    EXPECT_EQ(g.refs, free.refs);
    EXPECT_EQ(g.voxelMap, free.voxelMap);
    EXPECT_LE(g.stats.peakBuildBytes, o.maxBuildBytes);
    EXPECT_LE(free.stats.peakBuildBytes, adaptiveBuildByteBound(s.triangleCount(), o));
}

TEST(BuildLimit, DefaultFromTheMachine) {
    EXPECT_EQ(parseMemAvailable("MemTotal:       24683496 kB\nMemFree:        23630260 kB\n"
                                "MemAvailable:   24202152 kB\nBuffers:            3428 kB\n"),
              uint64_t(24202152) * 1024);
    EXPECT_EQ(parseMemAvailable("MemTotal: 1 kB\n"), 0u);
    EXPECT_EQ(parseMemAvailable(""), 0u);
    if (std::filesystem::exists("/proc/meminfo")) {
        // Half of what is available, read a moment apart from this test's own read: other
        // processes (the tests running beside it) move MemAvailable in between, so within 10 %.
        const double available = double(availableMemoryBytes());
        EXPECT_GT(available, double(uint64_t(64) << 20));
        EXPECT_NEAR(double(defaultBuildByteLimit()), available / 2, 0.1 * available / 2);
    }
}

// A closed sphere mesh, then the degenerate triangles real files carry by the ten thousand:
// triangles repeating a vertex of the sphere, zero-area needles along its surface, and a hot
// spot of points and collinear triangles piled on one place.
Scene sphereMesh(int nu, int nv) {
    Scene s;
    s.materials.push_back({});
    auto at = [&](int i, int j) {
        const double th = M_PI * j / nv, ph = 2 * M_PI * (i % nu) / nu;
        return vec3(glm::dvec3(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)));
    };
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            if (j != 0) s.addTriangle(at(i, j), at(i + 1, j), at(i + 1, j + 1), 0);
            if (j != nv - 1) s.addTriangle(at(i, j), at(i + 1, j + 1), at(i, j + 1), 0);
        }
    return s;
}

Scene withDegenerates(const Scene& clean, uint32_t each, uint64_t seed) {
    Scene s = clean;
    test::XorShift r(seed);
    auto vertex = [&] { return clean.vertices[r.next() % clean.vertices.size()]; };
    // Needles along a coordinate axis (exactly collinear in float), pointing inward so that the
    // scene's box stays the sphere's.
    auto needle = [&](const vec3& a, int k, float len) {
        vec3 d(0.0f);
        d[k] = a[k] > 0.0f ? -len : len;
        return d;
    };
    const vec3 hot = 0.5f * clean.vertices[clean.vertices.size() / 3];  // inside the sphere
    for (uint32_t i = 0; i < each; ++i) {
        const vec3 a = vertex(), b = vertex();
        s.addTriangle(a, a, b, 0);  // repeated vertex
        const vec3 d = needle(a, int(i % 3), 1e-3f * float(1 + r.next() % 1000) / 1000.0f);
        s.addTriangle(a, a + d, a + 2.0f * d, 0);  // needle on the surface
        s.addTriangle(hot, hot, hot, 0);            // point, all at one spot
        s.addTriangle(hot - d, hot, hot + d, 0);    // collinear through the same spot
    }
    return s;
}

TEST(BuildBounds, DegenerateTrianglesDriveNeitherGrid) {
    const Scene clean = sphereMesh(96, 48);
    const Scene dirty = withDegenerates(clean, 10000, 7);
    size_t zeroArea = 0, repeated = 0;
    for (const glm::uvec3& t : dirty.triangles) {
        zeroArea += hasZeroArea(dirty.vertices[t.x], dirty.vertices[t.y], dirty.vertices[t.z]);
        repeated += hasRepeatedVertex(dirty.vertices[t.x], dirty.vertices[t.y], dirty.vertices[t.z]);
    }
    std::printf("  %zu triangles with area, %zu more without (%zu with a repeated vertex)\n", clean.triangleCount(),
                zeroArea, repeated);
    ASSERT_EQ(zeroArea, 40000u);
    ASSERT_GE(repeated, 20000u);

    // Adaptive: the same lattice and the same split tree (the same voxels); the lists gain only
    // the needles, and nothing with a repeated vertex.
    for (double refine : {0.0, 0.5}) {
        AdaptiveBuildOptions o;
        o.refineStepCost = refine;
        o.threads = 2;
        const AdaptiveGrid a = buildAdaptiveGrid(clean, o), b = buildAdaptiveGrid(dirty, o);
        SCOPED_TRACE("refine " + std::to_string(refine));
        EXPECT_EQ(b.lattice, a.lattice);
        ASSERT_EQ(b.voxels.size(), a.voxels.size());
        ASSERT_EQ(b.tree.size(), a.tree.size());
        for (size_t i = 0; i < a.tree.size(); ++i) ASSERT_EQ(b.tree[i].axisPlane, a.tree[i].axisPlane) << "node " << i;
        EXPECT_FALSE(b.stats.budgetLimited);
        EXPECT_LE(b.refs.size(), a.refs.size() + 8 * 20000) << "needles and collinear ones listed far more than they overlap";
        for (uint32_t r : b.refs) {
            const glm::uvec3 t = dirty.triangles[r];
            ASSERT_FALSE(hasRepeatedVertex(dirty.vertices[t.x], dirty.vertices[t.y], dirty.vertices[t.z]));
        }
        EXPECT_LE(b.stats.peakBuildBytes, adaptiveBuildByteBound(dirty.triangleCount(), o));
    }

    // Uniform: the same resolution; the references gain only the needles.
    GridBuildOptions u;
    u.threads = 2;
    const UniformGrid a = buildUniformGrid(clean, u), b = buildUniformGrid(dirty, u);
    EXPECT_EQ(b.res, a.res);
    EXPECT_LE(b.refs.size(), a.refs.size() + 8 * 20000);
    for (uint32_t r : b.refs) {
        const glm::uvec3 t = dirty.triangles[r];
        ASSERT_FALSE(hasRepeatedVertex(dirty.vertices[t.x], dirty.vertices[t.y], dirty.vertices[t.z]));
    }
}

// The adaptive build's budgets bind where splitting cannot separate the triangles: 1,500 large
// triangles criss-crossing one box, each overlapping much of it, so every voxel of any size
// lists many of them, and 1,500 tiny ones that make the lattice fine (2^16 per axis): the lists
// would grow with every split down to single sub-voxels (the blow-up far from the origin, where
// sub-voxels below the float spacing separate nothing, looked the same). The build stops at the
// reference budget, within its byte bound, and says so.
TEST(BuildBounds, AdaptiveBudgetsBind) {
    Scene s;
    s.materials.push_back({});
    test::XorShift r(5);
    auto p = [&] { return vec3(r.uniform(), r.uniform(), r.uniform()); };
    for (int i = 0; i < 1500; ++i) s.addTriangle(p(), p(), p(), 0);
    for (int i = 0; i < 1500; ++i) {
        const vec3 a = p();
        s.addTriangle(a, a + vec3(1e-5f, 0, 0), a + vec3(0, 1e-5f, 1e-5f), 0);
    }
    AdaptiveBuildOptions o;
    o.threads = 2;
    const AdaptiveBudgets b = adaptiveBudgets(s.triangleCount(), o);
    EXPECT_EQ(b.voxels, kAdaptiveVoxelsPerTriangle * s.triangleCount() + kAdaptiveVoxelFloor);
    EXPECT_EQ(b.refs, kAdaptiveRefsPerTriangle * s.triangleCount() + kAdaptiveRefFloor);
    const AdaptiveGrid g = buildAdaptiveGrid(s, o);
    std::printf("  %u voxels (budget %llu), %zu references (budget %llu), %.1f MiB held at most (bound %.1f)\n",
                g.stats.voxels, (unsigned long long)b.voxels, g.refs.size(), (unsigned long long)b.refs,
                g.stats.peakBuildBytes / 1048576.0, adaptiveBuildByteBound(s.triangleCount(), o) / 1048576.0);
    EXPECT_TRUE(g.stats.budgetLimited);
    EXPECT_LE(g.voxels.size(), b.voxels);
    EXPECT_LE(g.refs.size(), b.refs);
    EXPECT_GT(g.refs.size(), b.refs / 2) << "the reference budget should be what stopped it";
    EXPECT_LE(g.stats.peakBuildBytes, adaptiveBuildByteBound(s.triangleCount(), o));
    EXPECT_NE(g.stats.summary().find("budget"), std::string::npos);
    // The voxel budget binds the same way (AdaptiveBuildOptions::maxVoxels lowers it).
    o.maxVoxels = 100;
    const AdaptiveGrid v = buildAdaptiveGrid(s, o);
    EXPECT_TRUE(v.stats.budgetLimited);
    EXPECT_EQ(v.voxels.size(), 100u);
}

// A real mesh (the Stanford bunny, 69,451 triangles of a 15 cm scan) placed at 1e5 and 1e6 by a
// scene file: in the local frame it builds both grids as at the origin. Kept in the world frame
// (its float vertices at 1e5, as a float file holds them) the precision cap bounds the builds.
TEST(BuildBounds, RealMeshFarFromTheOrigin) {
    const std::string bunny = std::string(GT_SHARED_ASSETS) + "/bunny.obj";
    if (!std::filesystem::exists(bunny)) GTEST_SKIP() << bunny << " not found";
    const std::filesystem::path dir = std::filesystem::path(GT_BINARY_DIR) / "test-out";
    std::filesystem::create_directories(dir);
    AdaptiveBuildOptions ao;  // as the app builds it
    ao.refineStepCost = 0.5;
    ao.maxMapSubVoxels = uint64_t(1) << 23;
    GridBuildOptions uo;
    uo.lambda = 8.0;
    const Scene near = loadObj(bunny);
    const AdaptiveGrid an = buildAdaptiveGrid(near, ao);
    const UniformGrid un = buildUniformGrid(near, uo);
    for (const double m : {1e5, 1e6}) {
        SCOPED_TRACE("at " + std::to_string(m));
        const std::filesystem::path file = dir / ("bunny_at_" + std::to_string(int(std::log10(m))) + ".json");
        {
            std::ofstream f(file);
            f << "{\"meshes\": [{\"file\": \"" << bunny << "\", \"transform\": {\"translate\": [" << m << ", " << -m
              << ", " << 0.5 * m << "]}}]}";
        }
        const Scene far = loadSceneFile(file.string()).scene;
        EXPECT_NEAR(far.origin.x, m, 1.0);
        EXPECT_NEAR(far.origin.y, -m, 1.0);
        EXPECT_NEAR(far.origin.z, 0.5 * m, 1.0);
        EXPECT_LT(coordinateMagnitude(far.localBounds()), 0.2);
        const auto t0 = std::chrono::steady_clock::now();
        const AdaptiveGrid a = buildAdaptiveGrid(far, ao);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        const UniformGrid u = buildUniformGrid(far, uo);
        std::printf("  local frame at %.0e: adaptive lattice %u x %u x %u, %u voxels (at the origin %u), %.0f ms, "
                    "%.1f MiB held; uniform %u x %u x %u\n",
                    m, a.lattice.x, a.lattice.y, a.lattice.z, a.stats.voxels, an.stats.voxels, ms,
                    a.stats.peakBuildBytes / 1048576.0, u.res.x, u.res.y, u.res.z);
        EXPECT_FALSE(a.stats.precisionCapped);
        EXPECT_FALSE(u.stats.precisionCapped);
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(double(a.lattice[k]), double(an.lattice[k]), 1.0);
            EXPECT_NEAR(double(u.res[k]), double(un.res[k]), 1.0);
        }
        EXPECT_NEAR(double(a.stats.voxels), double(an.stats.voxels), 0.02 * an.stats.voxels);
        EXPECT_NEAR(a.stats.refsPerTriangle, an.stats.refsPerTriangle, 0.05 * an.stats.refsPerTriangle);
        EXPECT_LE(a.stats.peakBuildBytes, adaptiveBuildByteBound(far.triangleCount(), ao));

        // The world frame: the same vertices as world floats, origin 0.
        Scene world = far;
        for (glm::vec3& v : world.vertices) v = glm::vec3(far.toWorld(v));
        world.origin = glm::dvec3(0.0);
        const AdaptiveGrid aw = buildAdaptiveGrid(world, ao);
        const UniformGrid uw = buildUniformGrid(world, uo);
        std::printf("  world frame at %.0e: adaptive lattice %u x %u x %u, %u voxels, %.1f refs/tri, %.1f MiB held; "
                    "uniform %u x %u x %u\n",
                    m, aw.lattice.x, aw.lattice.y, aw.lattice.z, aw.stats.voxels, aw.stats.refsPerTriangle,
                    aw.stats.peakBuildBytes / 1048576.0, uw.res.x, uw.res.y, uw.res.z);
        EXPECT_TRUE(aw.stats.precisionCapped);
        EXPECT_TRUE(uw.stats.precisionCapped);
        EXPECT_LE(aw.stats.peakBuildBytes, adaptiveBuildByteBound(world.triangleCount(), ao));
    }
}

}  // namespace
