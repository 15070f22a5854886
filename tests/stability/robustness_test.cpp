// Numerical stability, robustness: scale and position (hits, shadow acne and self-intersection,
// robust offset against a fixed epsilon), watertightness of closed meshes, thin / duplicate /
// zero-area triangles, long thin triangles, a huge triangle with a dense cluster, and seeded
// random rays (property test). Each case: uniform grid, adaptive grid (CPU traversal, the
// shaders' algorithm and float arithmetic) and, for camera rays, the GPU; all against the
// double-precision brute force.
#include <cstring>

#include "accuracy_metrics.h"
#include "stability/stability_common.h"

namespace gt::stab {
namespace {

// The lit plane with the box (8x8 ground quads, an open-bottomed box of 2x2 quads per face, a
// point light above) and its shading reference in double: the hard cases the accuracy report
// measures too (app/accuracy_cases.h, app/accuracy_metrics.h).
using acc::plainBoxScene;
using acc::referenceShading;
using acc::RefShade;

struct Placement {
    const char* name;
    double scale;
    glm::dvec3 offset;
};
const Placement kPlacements[] = {{"scale 1", 1.0, {0, 0, 0}},
                                 {"scale 1e-4", 1e-4, {0, 0, 0}},
                                 {"scale 1e4", 1e4, {0, 0, 0}},
                                 {"translated 1e5", 1.0, {1e5, 1e5, 1e5}}};

Camera placedCamera(const Placement& p, glm::dvec3 eye, glm::dvec3 target) {
    Camera cam;
    // The GPU receives the eye in float: give the reference the same eye.
    cam.eye = floatRounded(eye * p.scale + p.offset);
    cam.target = target * p.scale + p.offset;
    cam.fovDeg = 60;
    return cam;
}

// The renderer's offsetRay (shaders/shading.glsl), in C++.
glm::vec3 offsetRayCpu(glm::vec3 p, glm::vec3 n) {
    const float kOrigin = gpu::kOffsetOrigin, kFloatScale = gpu::kOffsetFloatScale, kIntScale = gpu::kOffsetIntScale;
    const glm::ivec3 of(kIntScale * n);
    glm::vec3 out;
    for (int k = 0; k < 3; ++k) {
        int32_t bits;
        std::memcpy(&bits, &p[k], 4);
        bits += (p[k] < 0.0f) ? -of[k] : of[k];
        float pi;
        std::memcpy(&pi, &bits, 4);
        out[k] = std::abs(p[k]) < kOrigin ? p[k] + kFloatScale * n[k] : pi;
    }
    return out;
}

constexpr uint32_t kShadeW = 96, kShadeH = 72;

TEST(Stability, ScaleAndPositionHits) {
    for (const Placement& pl : kPlacements) {
        for (int which = 0; which < 2; ++which) {
            const Scene s = transformed(which ? randomSoup(800, 81) : plainBoxScene(), pl.scale, pl.offset);
            const Grids g = buildGrids(s);
            RayStats st;
            CoverageStats cu, ca;
            Rng r(82);
            const glm::vec3 lo = g.ug.box.lo, hi = g.ug.box.hi, c = 0.5f * (lo + hi), ext = hi - lo;
            for (int i = 0; i < 1500; ++i) {
                const glm::vec3 o = (i % 2) ? r.inBox(lo, hi) : c + 1.5f * glm::length(ext) * r.dir();
                const glm::vec3 tgt = r.inBox(c - 0.3f * ext, c + 0.3f * ext);
                const glm::vec3 d = (i % 2) ? r.dir() : glm::normalize(tgt - o);
                checkRay(s, g, o, d, st);
                if (i % 10 == 0) {
                    checkUniformCoverage(g, o, d, cu);
                    checkAdaptiveCoverage(g, o, d, ca);
                }
            }
            const std::string what = std::string(which ? "soup " : "plane-box ") + pl.name;
            expectAgreement(st, what.c_str());
            expectCoverage(cu, (what + " uniform walk").c_str());
            expectCoverage(ca, (what + " adaptive walk").c_str());
            if (!which) {
                const Camera cam = placedCamera(pl, {0.0, 1.8, 2.0}, {0.0, 0.0, -0.2});
                expectGpu(gpuVsReference(s, g.ug, cam, 48, 36), (what + " uniform").c_str());
                expectGpu(gpuVsReference(s, g.ag, cam, 48, 36), (what + " adaptive").c_str());
            }
        }
    }
}

// GPU shadow acne: pixels the GPU shades as shadowed (colour differs from the same frame
// rendered without shadows) where the double reference says the light is visible, away from
// shadow boundaries. Expected 0 at every scale with the renderer's robust offset.
TEST(Stability, ShadowAcneGpu) {
    for (const Placement& pl : kPlacements) {
        const Scene s = transformed(plainBoxScene(), pl.scale, pl.offset);
        const Grids g = buildGrids(s);
        const Camera cam = placedCamera(pl, {0.0, 1.8, 2.0}, {0.0, 0.0, -0.2});
        const std::vector<RefShade> ref = referenceShading(s, cam, kShadeW, kShadeH);
        for (int adaptive = 0; adaptive < 2; ++adaptive) {
            TraceOptions opt;
            opt.width = kShadeW;
            opt.height = kShadeH;
            opt.shadows = true;
            const test::GpuFrame lit = adaptive ? test::renderOnGpu(s, g.ag, cam, opt) : test::renderOnGpu(s, g.ug, cam, opt);
            opt.shadows = false;
            const test::GpuFrame flat = adaptive ? test::renderOnGpu(s, g.ag, cam, opt) : test::renderOnGpu(s, g.ug, cam, opt);
            const acc::ShadowErrors e = acc::countShadowErrors(ref, lit.color, flat.color, lit.prim);
            const size_t counted = e.counted, shadowedRef = e.referenceShadowed, acne = e.acne, leaks = e.leaks;
            std::printf("  [gpu %s %s] pixels %zu (reference shadowed %zu): acne %zu, light leaks %zu\n",
                        adaptive ? "adaptive" : "uniform", pl.name, counted, shadowedRef, acne, leaks);
            EXPECT_GT(counted, size_t(kShadeW * kShadeH / 5));
            EXPECT_GT(shadowedRef, 50u);
            EXPECT_EQ(acne, 0u) << pl.name;
            // No light leaks (lit where the reference is shadowed) at any placement: the offset
            // is 4 ulps / 2^-20 near the origin (shared/layout.h). With the ray-tracing-gems
            // constants (256 ulps, 1/65536) the whole shadow leaked at 1e5 and 22 pixels at 1e-4.
            EXPECT_EQ(leaks, 0u) << pl.name;
        }
    }
}

// What a fixed epsilon does: the same shadow rays on the CPU (float traversal through both
// grids, hit point from barycentrics as the shader computes it) started with the robust offset
// or with a fixed 1e-4 along the normal, with and without skipping the triangle left.
TEST(Stability, ShadowOffsetFixedEpsilonVsRobust) {
    struct Method {
        const char* name;
        bool robust;
        float eps;
        bool skip;
    };
    const Method methods[] = {{"robust+skip (renderer)", true, 0, true},
                              {"robust, no skip", true, 0, false},
                              {"fixed 1e-4+skip", false, 1e-4f, true},
                              {"fixed 1e-4, no skip", false, 1e-4f, false},
                              {"no offset, no skip", false, 0.0f, false}};
    constexpr int kMethods = 5;
    size_t worstRobust = 0, worstFixed = 0;
    std::printf("  %-16s %-24s %8s %8s %8s\n", "placement", "shadow ray start", "pixels", "acne", "leaks");
    for (const Placement& pl : kPlacements) {
        const Scene s = transformed(plainBoxScene(), pl.scale, pl.offset);
        const Grids g = buildGrids(s);
        const Camera cam = placedCamera(pl, {0.0, 1.8, 2.0}, {0.0, 0.0, -0.2});
        const std::vector<RefShade> ref = referenceShading(s, cam, kShadeW, kShadeH);
        const Camera::Basis b = cam.basis(kShadeW, kShadeH);
        const glm::vec3 fF(b.f), rF(b.r), uF(b.u), eyeF(cam.eye), light(s.lightPosition());
        size_t acne[kMethods][2] = {}, leaks[kMethods][2] = {}, counted = 0;
        for (uint32_t y = 0; y < kShadeH; ++y)
            for (uint32_t x = 0; x < kShadeW; ++x) {
                const size_t i = size_t(y) * kShadeW + x;
                if (!ref[i].valid) continue;
                // The shader's primary ray, in float.
                const float sx = 2.0f * (float(x) + 0.5f) / float(kShadeW) - 1.0f, sy = 1.0f - 2.0f * (float(y) + 0.5f) / float(kShadeH);
                const glm::vec3 d = glm::normalize(fF + sx * rF + sy * uF);
                const CpuHit h = traceUniformCpu(s, g.ug, g.occ, eyeF, d);
                if (h.prim != ref[i].prim) continue;
                ++counted;
                // Barycentrics of the float ray's hit (double), point in float as the shader forms it.
                const glm::uvec3 t = s.triangles[h.prim];
                const glm::vec3 v0 = s.vertices[t.x], v1 = s.vertices[t.y], v2 = s.vertices[t.z];
                const glm::dvec3 e1 = glm::dvec3(v1) - glm::dvec3(v0), e2 = glm::dvec3(v2) - glm::dvec3(v0);
                const glm::dvec3 nd = glm::cross(e1, e2);
                const double tp = glm::dot(glm::dvec3(v0) - glm::dvec3(eyeF), nd) / glm::dot(glm::dvec3(d), nd);
                const glm::dvec3 q = glm::dvec3(eyeF) + tp * glm::dvec3(d) - glm::dvec3(v0);
                const double d11 = glm::dot(e1, e1), d12 = glm::dot(e1, e2), d22 = glm::dot(e2, e2);
                const double q1 = glm::dot(q, e1), q2 = glm::dot(q, e2), den = d11 * d22 - d12 * d12;
                const float b1 = float((d22 * q1 - d12 * q2) / den), b2 = float((d11 * q2 - d12 * q1) / den);
                const glm::vec3 p = v0 + b1 * (v1 - v0) + b2 * (v2 - v0);
                glm::vec3 n = glm::normalize(glm::cross(v1 - v0, v2 - v0));
                if (glm::dot(n, d) > 0.0f) n = -n;
                for (int m = 0; m < kMethods; ++m) {
                    const Method& me = methods[m];
                    const glm::vec3 o = me.robust ? offsetRayCpu(p, n) : p + me.eps * n;
                    const glm::vec3 sd = glm::normalize(light - o);
                    const float len = glm::length(light - o);
                    const uint32_t skip = me.skip ? h.prim : kMiss;
                    const bool occU = traceUniformCpu(s, g.ug, g.occ, o, sd, 0.0f, len, true, skip).hit();
                    const bool occA = traceAdaptiveCpu(s, g.ag, o, sd, 0.0f, len, true, skip).hit();
                    for (int gi = 0; gi < 2; ++gi) {
                        const bool occ = gi ? occA : occU;
                        acne[m][gi] += occ && !ref[i].shadowed;
                        leaks[m][gi] += !occ && ref[i].shadowed;
                    }
                }
            }
        EXPECT_GT(counted, size_t(kShadeW * kShadeH / 5));
        for (int m = 0; m < kMethods; ++m) {
            std::printf("  %-16s %-24s %8zu %8zu %8zu   (adaptive: acne %zu, leaks %zu)\n", pl.name, methods[m].name, counted,
                        acne[m][0], leaks[m][0], acne[m][1], leaks[m][1]);
            EXPECT_EQ(acne[m][0], acne[m][1]) << "the two grids answer shadow rays alike";
        }
        // The renderer's way (robust offset + skipping the triangle left): no acne and no leaks
        // at any scale. The offset alone (no skip) is not enough at scale 1e4: the ground lies at
        // y = 0, where offsetRay adds only an absolute offset, while the triangle test's error
        // scales with |x|, |z| ~ 1e4.
        EXPECT_EQ(acne[0][0], 0u) << pl.name;
        EXPECT_EQ(leaks[0][0], 0u) << pl.name;
        worstRobust = std::max(worstRobust, acne[0][0]);
        worstFixed = std::max(worstFixed, acne[3][0]);
    }
    std::printf("  worst acne over the placements: renderer (robust offset + skip) %zu, fixed 1e-4 (no skip) %zu\n",
                worstRobust, worstFixed);
    EXPECT_EQ(worstRobust, 0u);
    EXPECT_GT(worstFixed, 10u) << "a fixed epsilon should show acne at some scale";
}

// ---------------------------------------------------------------------------------------------
// Watertightness: rays from inside closed meshes aimed exactly at shared vertices and at points
// on shared edges must hit (no ray slips between triangles), through every grid.
void watertight(const Scene& s, const std::vector<glm::vec3>& origins, const char* what) {
    const Grids g = buildGrids(s);
    RayStats st;
    uint64_t missU = 0, missF = 0, missA = 0, missRef = 0, rays = 0;
    std::vector<glm::vec3> targets;
    for (const glm::uvec3& t : s.triangles) {
        const glm::vec3 v[3] = {s.vertices[t.x], s.vertices[t.y], s.vertices[t.z]};
        for (int e = 0; e < 3; ++e) {
            targets.push_back(v[e]);
            const glm::vec3 a = v[e], b = v[(e + 1) % 3];
            for (float f : {0.5f, 1.0f / 3.0f, 0.01f}) targets.push_back(a + f * (b - a));
        }
    }
    for (const glm::vec3& o : origins)
        for (const glm::vec3& tg : targets) {
            const glm::vec3 d = glm::normalize(tg - o);
            ++rays;
            missU += !traceUniformCpu(s, g.ug, g.occ, o, d).hit();
            missF += !traceUniformCpu(s, g.ug, g.occFull, o, d).hit();
            missA += !traceAdaptiveCpu(s, g.ag, o, d).hit();
            if (rays % 4 == 0) missRef += !checkRay(s, g, o, d, st).hit();
        }
    std::printf("  [%s] %llu rays at vertices/edges: misses uniform %llu, uniform-plain %llu, adaptive %llu, reference %llu\n",
                what, (unsigned long long)rays, (unsigned long long)missU, (unsigned long long)missF,
                (unsigned long long)missA, (unsigned long long)missRef);
    EXPECT_EQ(missU, 0u) << what;
    EXPECT_EQ(missF, 0u) << what;
    EXPECT_EQ(missA, 0u) << what;
    EXPECT_EQ(missRef, 0u) << what;
    expectAgreement(st, what);
}

TEST(Stability, WatertightSphereAndCube) {
    const Scene sphere = tessellatedSphere({0.1f, 0.05f, -0.02f}, 1.0f, 32, 16);
    watertight(sphere, {{0.1f, 0.05f, -0.02f}, {0.3f, -0.2f, 0.1f}, {-0.5f, 0.4f, 0.3f}}, "sphere");
    const Scene cube = tessellatedCube(-1.0f, 1.0f, 5);
    watertight(cube, {{0, 0, 0}, {0.2f, -0.3f, 0.45f}, {-0.7f, 0.7f, -0.7f}}, "cube");
    // Duplicated sphere: every triangle twice; still no misses, ties between the copies.
    Scene dup = sphere;
    for (size_t i = 0, n = sphere.triangles.size(); i < n; ++i) {
        const glm::uvec3 t = sphere.triangles[i];
        dup.addTriangle(sphere.vertices[t.x], sphere.vertices[t.y], sphere.vertices[t.z], 0);
    }
    watertight(dup, {{0.3f, -0.2f, 0.1f}}, "duplicated sphere");
}

// GPU: camera inside the sphere / cube looking at a shared vertex: every pixel must hit.
TEST(Stability, WatertightGpu) {
    const glm::vec3 c(0.1f, 0.05f, -0.02f);
    const Scene sphere = tessellatedSphere(c, 1.0f, 32, 16);
    const Grids gs = buildGrids(sphere);
    const Scene cube = tessellatedCube(-1.0f, 1.0f, 5);
    const Grids gc = buildGrids(cube);
    struct View {
        const Scene* s;
        const Grids* g;
        glm::dvec3 eye, target;
        const char* name;
    };
    const glm::vec3 sv = sphere.vertices[sphere.triangles[100].y];
    const View views[] = {{&sphere, &gs, glm::dvec3(c), glm::dvec3(sv), "sphere from centre at vertex"},
                          {&sphere, &gs, {0.3, -0.2, 0.1}, glm::dvec3(sv), "sphere off-centre at vertex"},
                          {&cube, &gc, {0, 0, 0}, {1, 1, 1}, "cube from centre at corner"},
                          {&cube, &gc, {0.2, -0.3, 0.45}, {1, 0.2, -0.6}, "cube at edge vertex"}};
    for (const View& v : views)
        for (int variant = 0; variant < 2; ++variant) {
            const bool adaptive = variant & 1;
            TraceOptions o;
            Camera cam;
            cam.eye = v.eye;
            cam.target = v.target;
            cam.fovDeg = 90;
            const GpuStats st = adaptive ? gpuVsReference(*v.s, v.g->ag, cam, 64, 64, false, nullptr, o)
                                         : gpuVsReference(*v.s, v.g->ug, cam, 64, 64, false, nullptr, o);
            const std::string what = std::string(v.name) + (adaptive ? " adaptive" : " uniform");
            expectGpu(st, what.c_str());
            EXPECT_EQ(st.gpuMisses, 0u) << what;
            EXPECT_EQ(st.hits, st.pixels) << what;
        }
}

TEST(Stability, ThinDuplicateAndZeroAreaTriangles) {
    Scene s = emptyScene("thin");
    // A full fan of 2000 slivers around the origin in z = 0, and a narrow fan of 400 slivers
    // each 2.5e-6 rad wide (about 20 float ulps at radius 1); rim vertices shared.
    auto fan = [&](glm::vec3 c, int n, double a0, double a1, float radius) {
        std::vector<glm::vec3> rim;
        for (int i = 0; i <= n; ++i) {
            const double a = a0 + (a1 - a0) * i / n;
            rim.push_back(c + radius * glm::vec3(glm::dvec3(std::cos(a), std::sin(a), 0)));
        }
        if (a1 - a0 >= 2 * M_PI - 1e-12) rim.back() = rim.front();
        for (int i = 0; i < n; ++i) s.addTriangle(c, rim[i], rim[i + 1], 0);
    };
    fan({0, 0, 0}, 2000, 0, 2 * M_PI, 1.0f);
    fan({0, 0, 0.5f}, 400, 0.3, 0.301, 1.0f);
    const size_t real = s.triangles.size();
    // Duplicates of some slivers, and zero-area triangles: collinear and single-point.
    for (size_t i = 0; i < real; i += 7) {
        const glm::uvec3 t = s.triangles[i];
        s.addTriangle(s.vertices[t.x], s.vertices[t.y], s.vertices[t.z], 0);
    }
    Rng r(91);
    for (int i = 0; i < 300; ++i) {
        const glm::vec3 a = r.inBox(glm::vec3(-1, -1, -0.2f), glm::vec3(1, 1, 0.7f)), b = r.inBox(glm::vec3(-1, -1, -0.2f), glm::vec3(1, 1, 0.7f));
        if (i % 3 == 0) s.addTriangle(a, a, a, 0);
        else if (i % 3 == 1) s.addTriangle(a, b, 0.5f * (a + b), 0);
        else s.addTriangle(a, b, a, 0);
    }
    const Grids g = buildGrids(s);
    RayStats st;
    uint64_t missFan = 0, fanRays = 0;
    for (int i = 0; i < 4000; ++i) {
        // Aimed into the fans' interiors (hits required), or anywhere.
        glm::vec3 tgt;
        if (i % 2 == 0) {
            const double a = (i % 4 == 0) ? r.uniform() * 2 * M_PI : 0.3 + 0.001 * r.uniform();
            const double rad = 0.02 + 0.95 * r.uniform();
            tgt = glm::vec3(glm::dvec3(rad * std::cos(a), rad * std::sin(a), (i % 4 == 0) ? 0.0 : 0.5));
        } else {
            tgt = r.inBox(glm::vec3(-1), glm::vec3(1));
        }
        const glm::vec3 o = tgt + glm::vec3(r.range(-0.5f, 0.5f), r.range(-0.5f, 0.5f), 1.2f);
        const glm::vec3 d = glm::normalize(tgt - o);
        const RefHit ref = checkRay(s, g, o, d, st);
        if (i % 2 == 0) {
            ++fanRays;
            const bool hu = traceUniformCpu(s, g.ug, g.occ, o, d).hit(), ha = traceAdaptiveCpu(s, g.ag, o, d).hit();
            missFan += !hu + !ha + !ref.hit();
        }
        // Zero-area triangles are never the answer.
        const CpuHit hu = traceUniformCpu(s, g.ug, g.occ, o, d);
        if (hu.hit()) {
            EXPECT_LT(hu.prim, real + (real + 6) / 7) << "zero-area triangle hit: " << fmtRay(o, d);
        }
    }
    std::printf("  [fans] %llu rays into the fans: %llu misses\n", (unsigned long long)fanRays, (unsigned long long)missFan);
    EXPECT_EQ(missFan, 0u);
    expectAgreement(st, "thin/duplicate/zero-area");
    Camera cam;
    cam.eye = {0.05, -0.1, 2.0};
    cam.target = {0.0, 0.0, 0.0};
    cam.fovDeg = 60;
    expectGpu(gpuVsReference(s, g.ug, cam, 48, 48), "fans uniform");
    expectGpu(gpuVsReference(s, g.ag, cam, 48, 48), "fans adaptive");
}

TEST(Stability, LongThinTrianglesSpanningTheGrid) {
    Scene s = randomSoup(1500, 101, 0.05f);
    const size_t first = s.triangles.size();
    // Needles from corner to corner and along the axes, 1e-3 wide, across the whole box.
    s.addTriangle({-1, -1, -1}, {1, 1, 1}, {1, 1, 1.001f}, 0);
    s.addTriangle({-1, 1, -1}, {1, -1, 1}, {1.001f, -1, 1}, 0);
    s.addTriangle({-1, 0.1f, 0.2f}, {1, 0.1f, 0.2f}, {1, 0.101f, 0.2f}, 0);
    s.addTriangle({0.3f, -1, -0.4f}, {0.3f, 1, -0.4f}, {0.3f, 1, -0.399f}, 0);
    s.addTriangle({-0.2f, 0.6f, -1}, {-0.2f, 0.6f, 1}, {-0.201f, 0.6f, 1}, 0);
    const Grids g = buildGrids(s);
    RayStats st;
    Rng r(102);
    uint64_t needleHits = 0, needleRays = 0;
    for (int i = 0; i < 4000; ++i) {
        const uint32_t k = uint32_t(first + r.next() % 5);
        const glm::uvec3 t = s.triangles[k];
        double u = r.uniform(), v = r.uniform();
        if (u + v > 1) u = 1 - u, v = 1 - v;
        const glm::vec3 tgt = glm::vec3(glm::dvec3(s.vertices[t.x]) * (1 - u - v) + glm::dvec3(s.vertices[t.y]) * u + glm::dvec3(s.vertices[t.z]) * v);
        const glm::vec3 o = (i % 2) ? tgt + 3.0f * r.dir() : r.inBox(glm::vec3(-1), glm::vec3(1));
        if (glm::length(tgt - o) < 1e-3f) continue;
        const glm::vec3 d = glm::normalize(tgt - o);
        const RefHit ref = checkRay(s, g, o, d, st);
        ++needleRays;
        needleHits += ref.hit();
    }
    std::printf("  [needles] %llu rays aimed at needles, %llu reference hits\n", (unsigned long long)needleRays, (unsigned long long)needleHits);
    EXPECT_GT(needleHits, needleRays / 2);
    expectAgreement(st, "long thin");
    Camera cam;
    cam.eye = {0.2, 0.3, 3.0};
    cam.target = {0, 0, 0};
    expectGpu(gpuVsReference(s, g.ug, cam, 48, 48), "needles uniform");
    expectGpu(gpuVsReference(s, g.ag, cam, 48, 48), "needles adaptive");
}

Scene hugeAndCluster() {
    Scene s = emptyScene("huge+cluster");
    s.addTriangle({-1000, -1000, 0}, {1000, -1000, 0}, {0, 1000, 0}, 0);
    Rng r(111);
    for (int i = 0; i < 3000; ++i) {
        const glm::vec3 c = r.inBox(glm::vec3(-0.01f, -0.01f, 0.001f), glm::vec3(0.01f, 0.01f, 0.02f));
        s.addTriangle(c, c + r.inBox(glm::vec3(-1e-3f), glm::vec3(1e-3f)), c + r.inBox(glm::vec3(-1e-3f), glm::vec3(1e-3f)), 0);
    }
    return s;
}

TEST(Stability, HugeTrianglePlusDenseCluster) {
    const Scene s = hugeAndCluster();
    const Grids g = buildGrids(s);
    RayStats st;
    Rng r(112);
    for (int i = 0; i < 3000; ++i) {
        glm::vec3 o, tgt;
        switch (i % 3) {
            case 0: o = glm::vec3(r.range(-0.05f, 0.05f), r.range(-0.05f, 0.05f), 0.05f); tgt = r.inBox(glm::vec3(-0.01f, -0.01f, 0), glm::vec3(0.01f, 0.01f, 0.02f)); break;
            case 1: o = glm::vec3(r.range(-500, 500), r.range(-500, 500), 300.0f); tgt = r.inBox(glm::vec3(-0.02f, -0.02f, 0), glm::vec3(0.02f, 0.02f, 0.02f)); break;
            default: o = r.inBox(glm::vec3(-800, -800, -10), glm::vec3(800, 800, 100)); tgt = glm::vec3(r.range(-600, 600), r.range(-600, 400), 0.0f);
        }
        if (glm::length(tgt - o) == 0.0f) continue;
        checkRay(s, g, o, glm::normalize(tgt - o), st);
    }
    expectAgreement(st, "huge + cluster");
    Camera cam;
    cam.eye = {0.003, -0.004, 0.05};
    cam.target = {0, 0, 0.01};
    cam.fovDeg = 60;
    expectGpu(gpuVsReference(s, g.ug, cam, 40, 40), "cluster close-up uniform");
    expectGpu(gpuVsReference(s, g.ag, cam, 40, 40), "cluster close-up adaptive");
}

// Property test: seeded random rays, thousands per scene, both grids vs the brute force; GPU
// camera rays for a few of the scenes.
TEST(Stability, RandomRaysProperty) {
    struct Case {
        const char* name;
        Scene s;
        bool gpu;
    };
    std::vector<Case> cases;
    cases.push_back({"soup", randomSoup(2000, 121), true});
    cases.push_back({"sphere", tessellatedSphere({0, 0, 0}, 1.0f, 48, 24), true});
    cases.push_back({"cube", tessellatedCube(-1, 1, 8), false});
    cases.push_back({"plane-box", plainBoxScene(), false});
    cases.push_back({"huge+cluster", hugeAndCluster(), false});
    cases.push_back({"soup translated 1e5", transformed(randomSoup(1000, 122), 1.0, {1e5, -1e5, 1e5}), true});
    cases.push_back({"soup scaled 1e-4", transformed(randomSoup(1000, 123), 1e-4, {0, 0, 0}), false});
    for (Case& c : cases) {
        const Grids g = buildGrids(c.s);
        RayStats st;
        Rng r(124);
        const glm::vec3 lo = g.ug.box.lo, hi = g.ug.box.hi, ctr = 0.5f * (lo + hi), ext = hi - lo;
        const float diag = glm::length(ext);
        const int n = c.s.triangles.size() > 2500 ? 2500 : 4000;
        for (int i = 0; i < n; ++i) {
            glm::vec3 o, d;
            if (i % 3 == 0) {
                o = r.inBox(lo, hi);
                d = r.dir();
            } else {
                o = ctr + diag * r.range(0.6f, 2.0f) * r.dir();
                d = glm::normalize(r.inBox(ctr - 0.4f * ext, ctr + 0.4f * ext) - o);
            }
            checkRay(c.s, g, o, d, st);
        }
        expectAgreement(st, c.name);
        EXPECT_GT(st.hits, st.rays / 10) << c.name;
        if (c.gpu) {
            const Camera cam = Camera::defaultFor(c.s.bounds(), 64, 48);
            Camera camF = cam;
            camF.eye = floatRounded(cam.eye);
            expectGpu(gpuVsReference(c.s, g.ug, camF, 64, 48), (std::string(c.name) + " uniform").c_str());
            expectGpu(gpuVsReference(c.s, g.ag, camF, 64, 48), (std::string(c.name) + " adaptive").c_str());
        }
    }
}

}  // namespace
}  // namespace gt::stab
