// Real-size features far from the origin (docs/stability.md): meshes whose triangles
// are a few float ulps wide at 10^5 and 10^6, as georeferenced CAD, GIS and scan data are.
// Their vertices are world floats there (what a float file holds); the scene keeps them in its
// local frame (scene.h), and both grids, both CPU walks and the GPU must agree with the double
// brute force on those same float vertices, with grids as fine as at the origin and the
// adaptive build within its memory bound. A second group keeps such meshes in the world frame
// (origin 0, as a scene built without the local frame is): the precision cap must then keep
// both builds bounded and the walks exact, on coarser grids.
#include "stability/stability_common.h"

#include <cmath>
#include <string>

#include "accel/grid_common.h"

namespace gt::stab {
namespace {

// Float spacing at magnitude m (2^-23 of the binade's lower power of two).
double ulpAt(double m) { return std::ldexp(1.0, std::ilogb(m) - 23); }

// A world position rounded to float, as a float file stores it.
glm::dvec3 worldFloat(const glm::dvec3& p) { return floatRounded(p); }

// Closed UV sphere of `radius` around world point c, vertices world floats (shared, so edges
// stay bit-identical), in the world frame (origin 0) until the caller moves it.
Scene farSphere(const glm::dvec3& c, double radius, int nu, int nv) {
    Scene s = emptyScene("far sphere");
    std::vector<glm::dvec3> v;
    v.push_back(worldFloat(c + glm::dvec3(0, radius, 0)));
    for (int j = 1; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            const double th = M_PI * j / nv, ph = 2 * M_PI * i / nu;
            v.push_back(worldFloat(c + radius * glm::dvec3(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph))));
        }
    v.push_back(worldFloat(c - glm::dvec3(0, radius, 0)));
    const uint32_t south = uint32_t(v.size() - 1);
    auto at = [&](int i, int j) -> uint32_t {
        if (j == 0) return 0;
        if (j == nv) return south;
        return uint32_t(1 + (j - 1) * nu + (i % nu));
    };
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            if (j != 0) s.triangles.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
            if (j != nv - 1) s.triangles.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
        }
    s.materialIds.assign(s.triangles.size(), 0);
    s.vertices.assign(v.begin(), v.end());  // world == local while origin is 0
    return s;
}

// A dense height field of n x n quads, `step` apart, heights jittered by whole steps, around
// world point c: triangles `step` wide.
Scene farPatch(const glm::dvec3& c, double step, int n, uint64_t seed) {
    Scene s = emptyScene("far patch");
    Rng r(seed);
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double h = double(int(r.next() % 7) - 3) * step;
            s.vertices.push_back(glm::vec3(worldFloat(c + glm::dvec3((i - n / 2) * step, h, (j - n / 2) * step))));
        }
    auto at = [&](int i, int j) { return uint32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            s.triangles.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
            s.triangles.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
        }
    s.materialIds.assign(s.triangles.size(), 0);
    return s;
}

// A cluster of `count` such spheres (radius 6..12 ulps) in a box of 48 ulps: 528 triangles each,
// so densely packed that the uniform grid's cells (lambda 8) are under an ulp in world
// coordinates, the case where the walk loses hits and the adaptive build's lists explode there.
Scene farCluster(const glm::dvec3& c, double u, int count, uint64_t seed) {
    Scene s = emptyScene("far cluster");
    Rng r(seed);
    for (int k = 0; k < count; ++k) {
        const glm::dvec3 p = c + 48.0 * u * glm::dvec3(r.uniform() - 0.5, r.uniform() - 0.5, r.uniform() - 0.5);
        const Scene one = farSphere(p, u * (6.0 + 6.0 * r.uniform()), 24, 12);
        const uint32_t base = uint32_t(s.vertices.size());
        s.vertices.insert(s.vertices.end(), one.vertices.begin(), one.vertices.end());
        for (const glm::uvec3& t : one.triangles) s.triangles.push_back(t + glm::uvec3(base));
    }
    s.materialIds.assign(s.triangles.size(), 0);
    return s;
}

struct FarCase {
    std::string name;
    Scene scene;  // world frame
};

std::vector<FarCase> farCases() {
    std::vector<FarCase> cases;
    for (const double m : {1e5, 1e6}) {
        const glm::dvec3 c(m + 0.3 * m, -m, 0.7 * m);  // every coordinate far out, none in the same binade
        const char* at = m == 1e5 ? " at 1e5" : " at 1e6";
        // Sphere of radius 12 ulps of its largest coordinate: 24 x 12 triangles about 3 ulps wide.
        const double big = ulpAt(1.3 * m);
        cases.push_back({std::string("sphere") + at, farSphere(c, 12.0 * big, 24, 12)});
        // Patch of 48 x 48 quads 2 ulps apart.
        cases.push_back({std::string("patch") + at, farPatch(c, 2.0 * big, 48, uint64_t(m))});
        // 60 spheres in 48 ulps (31,680 triangles).
        cases.push_back({std::string("cluster") + at, farCluster(c, big, 60, uint64_t(m) + 1)});
    }
    return cases;
}

// The uniform grid as the app builds it on GPUs (lambda 8).
GridBuildOptions uniformOptions() {
    GridBuildOptions o;
    o.lambda = 8.0;
    return o;
}

// Rays around the mesh, in the scene's local frame: from a shell of 3 extents around its centre
// toward points of its box, and from points inside the box in any direction. Positions are
// drawn in double and rounded to float once (origins) or used in double (targets), so that in
// the world frame, where floats are 1 ulp of 10^5 apart, rays are not all aimed through the
// vertices' lattice.
template <typename F>
void forRays(const Scene& s, int count, uint64_t seed, F&& f) {
    const Bounds b = s.localBounds();
    const glm::dvec3 lo(b.lo), hi(b.hi), c = 0.5 * (lo + hi), e = hi - lo;
    const double reach = 3.0 * glm::length(e);
    Rng r(seed);
    auto inBox = [&](const glm::dvec3& a, const glm::dvec3& z) {
        return glm::dvec3(a.x + (z.x - a.x) * r.uniform(), a.y + (z.y - a.y) * r.uniform(), a.z + (z.z - a.z) * r.uniform());
    };
    for (int i = 0; i < count; ++i) {
        const glm::dvec3 tgt = inBox(lo, hi);
        const glm::vec3 o(floatRounded((i % 3 == 2) ? inBox(lo - 0.1 * e, hi + 0.1 * e) : c + reach * glm::dvec3(r.dir())));
        const glm::vec3 d = (i % 3 == 2) ? r.dir() : glm::vec3(glm::normalize(tgt - glm::dvec3(o)));
        f(o, d);
    }
}

// A world camera a few extents in front of the mesh, whose eye is a float in the local frame
// (the GPU receives it so: the reference then traces the same rays).
Camera farCamera(const Scene& s) {
    const Bounds b = s.localBounds();
    const glm::dvec3 c(b.center());
    const double e = glm::length(glm::dvec3(b.extent()));
    Camera cam;
    cam.eye = s.toWorld(glm::vec3(floatRounded(c + glm::dvec3(0.25 * e, 0.55 * e, 0.9 * e))));
    cam.target = s.toWorld(glm::vec3(c));
    cam.fovDeg = 40;
    return cam;
}

TEST(LargeCoordinates, RealSizeFeaturesAgreeWithBruteForce) {
    for (FarCase& fc : farCases()) {
        SCOPED_TRACE(fc.name);
        Scene s = fc.scene;
        const Boundsd world = s.worldBounds();
        EXPECT_TRUE(s.recentre()) << "the local frame should move to the mesh";  // as the loaders do
        const Bounds local = s.localBounds();
        const double m = coordinateMagnitude(local), ext = double(glm::length(local.extent()));
        std::printf("  [%s] %zu triangles, world box centre %.1f %.1f %.1f, extent %.3g (%.0f float ulps there); "
                    "local magnitude %.3g\n",
                    fc.name.c_str(), s.triangleCount(), world.center().x, world.center().y, world.center().z, ext,
                    ext / ulpAt(std::max({std::abs(world.lo.x), std::abs(world.hi.x), std::abs(world.lo.y), std::abs(world.hi.y)})),
                    m);
        // The local vertices are the world floats moved exactly.
        for (size_t i = 0; i < fc.scene.vertices.size(); ++i)
            ASSERT_EQ(s.toWorld(s.vertices[i]), glm::dvec3(fc.scene.vertices[i])) << "vertex " << i;
        EXPECT_LE(m, ext);

        const Grids g = buildGrids(s, uniformOptions());
        // As fine as the same mesh gets at the origin: no precision cap anywhere.
        EXPECT_FALSE(g.ug.stats.precisionCapped);
        EXPECT_FALSE(g.ag.stats.precisionCapped);
        EXPECT_FALSE(g.ag.stats.budgetLimited);
        EXPECT_GT(g.ug.cellCount(), s.triangleCount());
        EXPECT_GT(g.ag.voxels.size(), s.triangleCount() / 8);
        // The adaptive build within its memory bound.
        AdaptiveBuildOptions ao;
        ao.threads = 2;
        EXPECT_LE(g.ag.stats.peakBuildBytes, adaptiveBuildByteBound(s.triangleCount(), ao));

        RayStats st;
        CoverageStats cu, ca;
        int i = 0;
        forRays(s, 3000, 501, [&](const glm::vec3& o, const glm::vec3& d) {
            checkRay(s, g, o, d, st);
            if (i++ % 10 == 0) {
                checkUniformCoverage(g, o, d, cu);
                checkAdaptiveCoverage(g, o, d, ca);
            }
        });
        EXPECT_GT(st.hits, st.rays / 4) << "the rays should hit the mesh";
        expectAgreement(st, fc.name.c_str());
        expectCoverage(cu, (fc.name + " uniform walk").c_str());
        expectCoverage(ca, (fc.name + " adaptive walk").c_str());

        // The GPU, from a world camera.
        const Camera cam = farCamera(s);
        const GpuStats gu = gpuVsReference(s, g.ug, cam, 64, 48);
        EXPECT_GT(gu.hits, gu.pixels / 8) << "the camera should see the mesh";
        expectGpu(gu, (fc.name + " uniform").c_str());
        expectGpu(gpuVsReference(s, g.ag, cam, 64, 48), (fc.name + " adaptive").c_str());
    }
}

// Without the local frame the coordinates stay at 10^5..10^6: the precision cap holds cells
// and sub-voxels at 64 ulps there, and the builds stay bounded and the walks exact (on coarse
// grids: this is what the local frame avoids).
TEST(LargeCoordinates, WorldFrameIsCappedBoundedAndExact) {
    for (FarCase& fc : farCases()) {
        SCOPED_TRACE(fc.name);
        const Scene& s = fc.scene;  // origin 0: vertices at 10^5..10^6
        ASSERT_EQ(s.origin, glm::dvec3(0.0));
        const Grids g = buildGrids(s, uniformOptions());
        EXPECT_TRUE(g.ug.stats.precisionCapped);
        EXPECT_TRUE(g.ag.stats.precisionCapped);
        // Cells of 64 ulps at least (or the whole box where it is narrower): here that leaves
        // a handful of cells for the whole mesh.
        const double minCell = 64.0 * std::ldexp(coordinateMagnitude(g.ag.box), -23) * (1.0 - 1e-6);
        for (int k = 0; k < 3; ++k) {
            const double whole = (double(g.ag.box.hi[k]) - double(g.ag.box.lo[k])) * (1.0 - 1e-6);
            EXPECT_GE(double(g.ug.cellSize[k]), std::min(minCell, whole)) << "axis " << k;
            EXPECT_GE(double(g.ag.subSize[k]), std::min(minCell, whole)) << "axis " << k;
        }
        AdaptiveBuildOptions ao;
        ao.threads = 2;
        EXPECT_LE(g.ag.stats.peakBuildBytes, adaptiveBuildByteBound(s.triangleCount(), ao));
        RayStats st;
        forRays(s, 1500, 502, [&](const glm::vec3& o, const glm::vec3& d) { checkRay(s, g, o, d, st); });
        expectAgreement(st, (fc.name + ", world frame").c_str());
    }
}

}  // namespace
}  // namespace gt::stab
