#pragma once
// Shared machinery of the numerical-stability suite (docs/stability.md): scene
// builders, both grids for a scene, the per-ray agreement rule against the double-precision
// brute force, exact (double) enumeration of the cells a segment crosses, step-bound checks and
// a GPU-vs-reference comparison for camera rays.
//
// CPU traversal (walkUniformGrid / traceUniformCpu, walkAdaptiveGrid / traceAdaptiveCpu) is the
// same algorithm in the same float arithmetic as shaders/dda_uniform.glsl and dda_adaptive.glsl;
// it stands in for the shader wherever a camera cannot express the ray (arbitrary origins,
// exact -0.0 components, rays started on the grid's boundary, shadow-ray experiments).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "accuracy_cases.h"

#include "accel/adaptive_grid.h"
#include "accel/uniform_grid.h"
#include "accel/uniform_grid_dda.h"
#include "reference/brute_force.h"
#include "render/gpu_fixture.h"
#include "scene/camera.h"
#include "scene/scene.h"

namespace gt::stab {

constexpr uint32_t kMiss = 0xFFFFFFFFu;
constexpr float kInfF = std::numeric_limits<float>::infinity();

// ---------------------------------------------------------------------------------------------
// Random numbers and scene builders: the hard cases `gridtrace accuracy` measures on are these
// (app/accuracy_cases.h), one definition for the suite and the report.
using acc::addQuad;
using acc::emptyScene;
using acc::floatRounded;
using acc::randomSoup;
using acc::Rng;
using acc::tessellatedCube;
using acc::tessellatedSphere;
using acc::transformed;

// ---------------------------------------------------------------------------------------------
// Both grids of a scene. occ: blocks of 4^3 cells as the renderer uses (empty blocks crossed in
// one step); occFull: every block marked occupied, the plain walk.
struct Grids {
    UniformGrid ug;
    Occupancy occ, occFull, occRadii;  // occRadii: occ with empty radii
    AdaptiveGrid ag;
};

inline Grids buildGrids(const Scene& s, GridBuildOptions uo = {}, AdaptiveBuildOptions ao = {}) {
    Grids g;
    uo.threads = uo.threads ? uo.threads : 2;
    ao.threads = ao.threads ? ao.threads : 2;
    g.ug = buildUniformGrid(s, uo);
    g.occ = buildOccupancy(g.ug, 0, 2);
    g.occRadii = g.occ;
    addEmptyRadii(g.occRadii);
    g.occFull = buildOccupancy(g.ug, 0, 0);
    std::fill(g.occFull.words.begin(), g.occFull.words.end(), ~0u);
    g.ag = buildAdaptiveGrid(s, ao);
    return g;
}

// ---------------------------------------------------------------------------------------------
// Agreement of one float traversal answer with the double brute force (docs/stability.md):
//   same  : same triangle (or both miss), t within kRelT relative + absolute slack;
//   tie   : different triangles, both hit at t equal to float precision (kFloatTie relative +
//           the absolute slack: coplanar / shared edge / duplicate triangles, which no float
//           tracer can order);
//   float : different triangles at t equal within kRelT where the float brute force (every
//           triangle through the traversal's own float test, intersectTriangleF) gives the
//           traversal's answer: the difference is the float test's precision (a triangle far
//           from the ray origin missed at its edge), not the walk's order;
//   near tie: the same without the float brute force's support: allowed on at most the graze
//           fraction of answers, so a walk that takes a slightly farther hit still fails;
//   graze : the reference ray nudged by 1e-6 (direction, relative) or 1e-6 of the scene diagonal
//           (origin) sees the traversal's answer;
//   wrong : anything else.
constexpr double kRelT = 1e-4;
constexpr double kFloatTie = 1e-6;  // about 8 float ulps of t

enum class Verdict { Same, Tie, NearTie, Graze, FloatT, Wrong };

struct RayStats {
    uint64_t rays = 0, hits = 0, same = 0, ties = 0, nearTies = 0, grazes = 0, floatT = 0, wrong = 0;
    uint32_t maxStepsU = 0, boundU = 0, maxStepsA = 0, boundA = 0;
    uint64_t boundReached = 0;
    std::string firstWrong;
    void print(const char* what) const {
        std::printf("  [%s] rays %llu hits %llu same %llu ties %llu near-ties %llu grazes %llu float-t %llu wrong %llu | steps uniform max %u (bound %u), adaptive max %u (bound %u)\n",
                    what, (unsigned long long)rays, (unsigned long long)hits, (unsigned long long)same,
                    (unsigned long long)ties, (unsigned long long)nearTies, (unsigned long long)grazes, (unsigned long long)floatT, (unsigned long long)wrong, maxStepsU, boundU,
                    maxStepsA, boundA);
    }
};

inline double maxAbs(const glm::dvec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }

// Rays, vertices and grids are in the scene's local frame (scene/scene.h); o is local.
inline double absSlack(const Scene& s, const glm::dvec3& o) {
    const Bounds b = s.localBounds();
    const double diag = b.empty() ? 1.0 : double(b.diagonal());
    const double mag = b.empty() ? 0.0 : std::max(maxAbs(glm::dvec3(b.lo)), maxAbs(glm::dvec3(b.hi)));
    return 1e-6 * diag + 1e-6 * std::max(mag, maxAbs(o));
}

// The nearest hit over all triangles with the traversal's float test (ties: the lower index).
inline std::pair<uint32_t, float> floatBruteForce(const Scene& s, const glm::vec3& o, const glm::vec3& d, float tMin,
                                                  float tMax) {
    uint32_t best = kMiss;
    float bestT = tMax;
    for (uint32_t i = 0; i < s.triangles.size(); ++i) {
        const glm::uvec3 tr = s.triangles[i];
        float t;
        if (intersectTriangleF(o, d, s.vertices[tr.x], s.vertices[tr.y], s.vertices[tr.z], tMin, bestT, t)) {
            best = i;
            bestT = t;
        }
    }
    return {best, bestT};
}

inline Verdict judge(const Scene& s, const glm::vec3& o, const glm::vec3& d, float tMin, float tMax, const RefHit& ref,
                     uint32_t prim, float t) {
    const glm::dvec3 od(o), dd(d);
    const double slack = absSlack(s, od);
    if (prim == ref.prim) {
        if (!ref.hit()) return Verdict::Same;
        if (std::abs(double(t) - ref.t) <= kRelT * ref.t + slack) return Verdict::Same;
        // Right triangle, t off: accepted only when it is the float triangle test's own t (the
        // shader's arithmetic, bit for bit), i.e. the traversal is exact and the error is the
        // conditioning of the float test (needles seen edge-on).
        const glm::uvec3 tr = s.triangles[prim];
        float tf;
        if (intersectTriangleF(o, d, s.vertices[tr.x], s.vertices[tr.y], s.vertices[tr.z], tMin, tMax, tf) && tf == t)
            return Verdict::FloatT;
        return Verdict::Wrong;
    }
    if (ref.hit() && prim != kMiss && std::abs(double(t) - ref.t) <= kFloatTie * ref.t + slack) return Verdict::Tie;
    if (ref.hit() && prim != kMiss && std::abs(double(t) - ref.t) <= kRelT * ref.t + slack) {
        const auto [fp, ft] = floatBruteForce(s, o, d, tMin, tMax);
        return fp == prim && ft == t ? Verdict::FloatT : Verdict::NearTie;
    }
    // A ray that starts on a surface: a hit within float precision of tMin (t ~ 0, the origin
    // itself) may be reported or not by either precision; the rest of the ray is then compared.
    if ((prim != kMiss && double(t) <= double(tMin) + slack) || (ref.hit() && ref.t <= double(tMin) + slack)) {
        const double t0 = double(tMin) + 2.0 * slack;
        const RefHit beyond = traceBruteForce(s, od, dd, t0, double(tMax));
        if (prim != kMiss && double(t) <= double(tMin) + slack) return Verdict::Tie;  // origin-on-surface hit
        if (beyond.prim == prim || (beyond.hit() && prim != kMiss && std::abs(double(t) - beyond.t) <= kRelT * beyond.t + slack))
            return Verdict::Tie;
    }
    // Graze: nudge the reference ray.
    glm::dvec3 a = std::abs(dd.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 p1 = glm::normalize(glm::cross(dd, a)), p2 = glm::cross(dd, p1);
    const Bounds b = s.localBounds();
    const double diag = b.empty() ? 1.0 : double(b.diagonal());
    for (int k = 0; k < 8; ++k) {
        const double sgn = (k & 1) ? -1.0 : 1.0;
        const glm::dvec3 pk = (k & 2) ? p2 : p1;
        glm::dvec3 o2 = od, d2 = dd;
        if (k & 4) o2 += sgn * 1e-6 * diag * pk;
        else d2 = glm::normalize(dd + sgn * 1e-6 * pk);
        const RefHit r2 = traceBruteForce(s, o2, d2, tMin, tMax);
        if (r2.prim == prim) return Verdict::Graze;
    }
    return Verdict::Wrong;
}

inline std::string fmtRay(const glm::vec3& o, const glm::vec3& d) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "o=(%.9g, %.9g, %.9g) d=(%.9g, %.9g, %.9g)", o.x, o.y, o.z, d.x, d.y, d.z);
    return buf;
}

// Traces one ray through both grids (uniform with block skipping, uniform plain, adaptive) and
// judges each against the brute force. Also records step counts against the loop bounds: a walk
// that uses all nx+ny+nz+3 (Lx+Ly+Lz+3) steps may have been cut short, so reaching the bound
// counts as a failure (a complete walk needs at most nx+ny+nz-2 cells).
inline RefHit checkRay(const Scene& s, const Grids& g, const glm::vec3& o, const glm::vec3& d, RayStats& st,
                       float tMin = 0.0f, float tMax = kInfF) {
    const RefHit ref = traceBruteForce(s, glm::dvec3(o), glm::dvec3(d), double(tMin), double(tMax));
    const CpuHit hu = traceUniformCpu(s, g.ug, g.occ, o, d, tMin, tMax);
    const CpuHit hf = traceUniformCpu(s, g.ug, g.occFull, o, d, tMin, tMax);
    const CpuHit ha = traceAdaptiveCpu(s, g.ag, o, d, tMin, tMax);
    st.boundU = uniformGridStepBound(g.ug);
    st.boundA = adaptiveGridStepBound(g.ag);
    // Step counts of the complete walks (no early exit at a hit) against the bound.
    const uint32_t nu = walkUniformGrid(g.ug, g.occFull, o, d, tMin, tMax, [](const glm::ivec3&, float) { return false; });
    const uint32_t nb = walkUniformGrid(g.ug, g.occ, o, d, tMin, tMax, [](const glm::ivec3&, float) { return false; });
    const uint32_t na = walkAdaptiveGrid(g.ag, o, d, tMin, tMax, [](uint32_t, float) { return false; });
    st.maxStepsU = std::max({st.maxStepsU, nu, nb});
    st.maxStepsA = std::max(st.maxStepsA, na);
    if (nu >= st.boundU || nb >= st.boundU || na >= st.boundA) {
        ++st.boundReached;
        ADD_FAILURE() << "step bound reached: uniform " << nu << "/" << nb << " of " << st.boundU << ", adaptive " << na
                      << " of " << st.boundA << " for " << fmtRay(o, d);
    }
    ++st.rays;
    st.hits += ref.hit();
    const struct {
        const char* name;
        const CpuHit& h;
    } all[] = {{"uniform", hu}, {"uniform-plain", hf}, {"adaptive", ha}};
    for (const auto& e : all) {
        const Verdict v = judge(s, o, d, tMin, tMax, ref, e.h.prim, e.h.t);
        switch (v) {
            case Verdict::Same: ++st.same; break;
            case Verdict::Tie: ++st.ties; break;
            case Verdict::NearTie: ++st.nearTies; break;
            case Verdict::Graze: ++st.grazes; break;
            case Verdict::FloatT: ++st.floatT; break;
            case Verdict::Wrong:
                ++st.wrong;
                if (st.firstWrong.empty()) {
                    char buf[512];
                    std::snprintf(buf, sizeof buf, "%s: %s: got prim %u t %.9g, reference prim %u t %.17g", e.name,
                                  fmtRay(o, d).c_str(), e.h.prim, e.h.t, ref.prim, ref.t);
                    st.firstWrong = buf;
                }
                break;
        }
    }
    return ref;
}

// Every ray agreed (float-precision ties allowed), grazes and near ties each at most
// maxGrazeFraction of the answers.
inline void expectAgreement(const RayStats& st, const char* what, double maxGrazeFraction = 1e-3) {
    st.print(what);
    EXPECT_EQ(st.wrong, 0u) << what << ": first disagreement: " << st.firstWrong;
    EXPECT_LE(double(st.grazes), maxGrazeFraction * 3.0 * double(st.rays) + 1.0) << what;
    EXPECT_LE(double(st.nearTies), maxGrazeFraction * 3.0 * double(st.rays) + 1.0) << what << ": near ties";
    EXPECT_EQ(st.boundReached, 0u) << what;
}

// ---------------------------------------------------------------------------------------------
// Exact cell coverage. The segment of the ray inside the grid box is cut, in double, at every
// cell plane it crosses; each piece of positive length lies in one cell, which the walk must
// visit (where the piece lies within tolerance of a cell plane, as for a ray running along a
// plane, either neighbour may be the one). Cells the walk visits must touch the segment (their
// box enlarged by the tolerance meets it), and none may come twice.
struct Segment {
    glm::dvec3 o, d;
    double t0, t1;
    bool valid;
};

inline Segment clipSegment(const Bounds& box, const glm::vec3& of, const glm::vec3& df, double tMin, double tMax) {
    Segment sg{glm::dvec3(of), glm::dvec3(df), tMin, tMax, true};
    for (int k = 0; k < 3; ++k) {
        if (df[k] == 0.0f) {
            if (sg.o[k] < box.lo[k] || sg.o[k] > box.hi[k]) sg.valid = false;
            continue;
        }
        double a = (double(box.lo[k]) - sg.o[k]) / sg.d[k], b = (double(box.hi[k]) - sg.o[k]) / sg.d[k];
        if (a > b) std::swap(a, b);
        sg.t0 = std::max(sg.t0, a);
        sg.t1 = std::min(sg.t1, b);
    }
    if (!(sg.t0 <= sg.t1)) sg.valid = false;
    return sg;
}

inline bool segmentMeetsBox(const Segment& sg, glm::dvec3 lo, glm::dvec3 hi) {
    double a = sg.t0, b = sg.t1;
    for (int k = 0; k < 3; ++k) {
        if (sg.d[k] == 0.0) {
            if (sg.o[k] < lo[k] || sg.o[k] > hi[k]) return false;
            continue;
        }
        double u = (lo[k] - sg.o[k]) / sg.d[k], v = (hi[k] - sg.o[k]) / sg.d[k];
        if (u > v) std::swap(u, v);
        a = std::max(a, u);
        b = std::min(b, v);
    }
    return a <= b;
}

// Lattice of planes lo + c·(hi − lo)/n per axis (the uniform grid's cells or the adaptive grid's
// sub-voxels). Calls need(candidates) for each piece of positive length: the lattice
// coordinates (per axis one or, within tol of a plane, two) the piece may be in.
template <typename Need>
void enumerateCrossedCells(const Segment& sg, const Bounds& box, glm::uvec3 n, glm::dvec3 tol, Need&& need) {
    std::vector<double> ts{sg.t0, sg.t1};
    const glm::dvec3 lo(box.lo), hi(box.hi), cs = (hi - lo) / glm::dvec3(n);
    for (int k = 0; k < 3; ++k) {
        if (sg.d[k] == 0.0) continue;
        for (uint32_t c = 1; c < n[k]; ++c) {
            const double t = (lo[k] + c * cs[k] - sg.o[k]) / sg.d[k];
            if (t > sg.t0 && t < sg.t1) ts.push_back(t);
        }
    }
    std::sort(ts.begin(), ts.end());
    const double dl = glm::length(sg.d);
    for (size_t i = 0; i + 1 < ts.size(); ++i) {
        const double len = (ts[i + 1] - ts[i]) * dl;
        if (!(len > 2.0 * std::min({tol.x, tol.y, tol.z}))) continue;  // touched, not crossed
        const glm::dvec3 m = sg.o + sg.d * (0.5 * (ts[i] + ts[i + 1]));
        std::vector<glm::uvec3> cands;
        glm::ivec3 c0, c1;
        for (int k = 0; k < 3; ++k) {
            const double f = (m[k] - lo[k]) / cs[k];
            const int base = std::clamp(int(std::floor(f)), 0, int(n[k]) - 1);
            c0[k] = c1[k] = base;
            const double frac = (m[k] - (lo[k] + base * cs[k]));
            if (frac < tol[k] && base > 0) c0[k] = base - 1;
            if (cs[k] - frac < tol[k] && base + 1 < int(n[k])) c1[k] = base + 1;
        }
        for (int z = c0.z; z <= c1.z; ++z)
            for (int y = c0.y; y <= c1.y; ++y)
                for (int x = c0.x; x <= c1.x; ++x) cands.push_back(glm::uvec3(x, y, z));
        need(cands, ts[i], ts[i + 1]);
    }
}

// Tolerance of the float walk: 1e-4 of a cell plus 16 float ulps of the coordinates' magnitude.
inline glm::dvec3 walkTolerance(const Bounds& box, glm::dvec3 cell, const glm::vec3& o) {
    const double mag = std::max({maxAbs(glm::dvec3(box.lo)), maxAbs(glm::dvec3(box.hi)), maxAbs(glm::dvec3(o))});
    return 1e-4 * cell + glm::dvec3(16.0 * mag * std::ldexp(1.0, -23));
}

struct CoverageStats {
    uint64_t walks = 0, cells = 0, skipped = 0, twice = 0, stray = 0;
    std::string first;
};

inline void checkUniformCoverage(const Grids& g, const glm::vec3& o, const glm::vec3& d, CoverageStats& cs,
                                 float tMin = 0.0f, float tMax = kInfF) {
    const UniformGrid& ug = g.ug;
    std::vector<glm::ivec3> walked;
    std::set<uint32_t> seen;
    walkUniformGrid(ug, g.occFull, o, d, tMin, tMax, [&](const glm::ivec3& c, float) {
        walked.push_back(c);
        if (!seen.insert(ug.cellIndex(glm::uvec3(c))).second) {
            ++cs.twice;
            if (cs.first.empty()) cs.first = "uniform cell twice: " + fmtRay(o, d);
        }
        return false;
    });
    ++cs.walks;
    cs.cells += walked.size();
    const Segment sg = clipSegment(ug.box, o, d, tMin, tMax);
    const glm::dvec3 tol = walkTolerance(ug.box, glm::dvec3(ug.cellSize), o);
    for (const glm::ivec3& c : walked) {
        const Boundsd cb = ug.cellBounds(glm::uvec3(c));
        if (!sg.valid || !segmentMeetsBox(sg, cb.lo - tol, cb.hi + tol)) {
            ++cs.stray;
            if (cs.first.empty()) cs.first = "uniform cell off the segment: " + fmtRay(o, d);
        }
    }
    if (!sg.valid) return;
    enumerateCrossedCells(sg, ug.box, ug.res, tol, [&](const std::vector<glm::uvec3>& cands, double, double) {
        for (const glm::uvec3& c : cands)
            if (seen.count(ug.cellIndex(c))) return;
        ++cs.skipped;
        if (cs.first.empty()) {
            char buf[128];
            std::snprintf(buf, sizeof buf, " (cell %u %u %u)", cands[0].x, cands[0].y, cands[0].z);
            cs.first = "uniform cell skipped: " + fmtRay(o, d) + buf;
        }
    });
}

inline void checkAdaptiveCoverage(const Grids& g, const glm::vec3& o, const glm::vec3& d, CoverageStats& cs,
                                  float tMin = 0.0f, float tMax = kInfF) {
    const AdaptiveGrid& ag = g.ag;
    std::set<uint32_t> seen;
    std::vector<uint32_t> walked;
    walkAdaptiveGrid(ag, o, d, tMin, tMax, [&](uint32_t v, float) {
        walked.push_back(v);
        if (!seen.insert(v).second) {
            ++cs.twice;
            if (cs.first.empty()) cs.first = "adaptive voxel twice: " + fmtRay(o, d);
        }
        return false;
    });
    ++cs.walks;
    cs.cells += walked.size();
    const Segment sg = clipSegment(ag.box, o, d, tMin, tMax);
    const glm::dvec3 tol = walkTolerance(ag.box, glm::dvec3(ag.subSize), o);
    for (uint32_t v : walked) {
        const Boundsd vb = ag.voxelBounds(v);
        if (!sg.valid || !segmentMeetsBox(sg, vb.lo - tol, vb.hi + tol)) {
            ++cs.stray;
            if (cs.first.empty()) cs.first = "adaptive voxel off the segment: " + fmtRay(o, d);
        }
    }
    if (!sg.valid) return;
    // A crossed sub-voxel is covered when it lies in the walk box of a visited voxel (its own
    // voxel's box without expansion; an expanded walk box crosses the voxels it lists whole).
    enumerateCrossedCells(sg, ag.box, ag.lattice, tol, [&](const std::vector<glm::uvec3>& cands, double, double) {
        for (const glm::uvec3& c : cands) {
            if (seen.count(ag.lookup(c))) return;
            for (uint32_t v : walked) {
                const AdaptiveVoxel& x = ag.voxels[v];
                if (glm::all(glm::greaterThanEqual(c, x.walkLo)) && glm::all(glm::lessThan(c, x.walkHi))) return;
            }
        }
        ++cs.skipped;
        if (cs.first.empty()) cs.first = "adaptive voxel skipped: " + fmtRay(o, d);
    });
}

inline void expectCoverage(const CoverageStats& cs, const char* what) {
    std::printf("  [%s] walks %llu cells %llu skipped %llu twice %llu stray %llu\n", what,
                (unsigned long long)cs.walks, (unsigned long long)cs.cells, (unsigned long long)cs.skipped,
                (unsigned long long)cs.twice, (unsigned long long)cs.stray);
    EXPECT_EQ(cs.skipped, 0u) << what << ": " << cs.first;
    EXPECT_EQ(cs.twice, 0u) << what << ": " << cs.first;
    EXPECT_EQ(cs.stray, 0u) << what << ": " << cs.first;
}

// ---------------------------------------------------------------------------------------------
// GPU (lavapipe, validation on) against the double brute force for the camera's primary rays:
// the same rule as judge(), with the graze nudge as gpu_reference_test's (1e-4 of a pixel).
struct GpuStats {
    size_t pixels = 0, hits = 0, same = 0, ties = 0, nearTies = 0, grazes = 0, wrong = 0, gpuMisses = 0;
    std::string firstWrong;
};

inline glm::dvec3 pixelDir(const Camera::Basis& b, double x, double y, uint32_t w, uint32_t h) {
    const double sx = 2.0 * (x + 0.5) / w - 1.0, sy = 1.0 - 2.0 * (y + 0.5) / h;
    return glm::normalize(b.f + sx * b.r + sy * b.u);
}

template <typename Grid>
GpuStats gpuVsReference(const Scene& s, const Grid& grid, const Camera& cam, uint32_t w, uint32_t h, bool shadows = false,
                        test::GpuFrame* out = nullptr, TraceOptions opt = {}) {
    opt.width = w;
    opt.height = h;
    opt.shadows = shadows;
    test::GpuFrame f = test::renderOnGpu(s, grid, cam, opt);
    const std::vector<RefHit> ref = renderBruteForce(s, cam, w, h);
    const Camera::Basis b = cam.basis(w, h);
    GpuStats st;
    const Bounds box = s.localBounds();
    const double diag = box.empty() ? 1.0 : double(box.diagonal());
    const glm::dvec3 eye = s.toLocal(cam.eye);  // the camera is world, the rays local
    const double slack = absSlack(s, eye);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            ++st.pixels;
            const RefHit& r = ref[i];
            st.hits += r.hit();
            st.gpuMisses += f.prim[i] == kMiss;
            const double gt = f.t[i];
            if (f.prim[i] == r.prim) {
                if (!r.hit() ? std::isinf(gt) : std::abs(gt - r.t) <= kRelT * r.t + slack) {
                    ++st.same;
                    continue;
                }
            } else if (r.hit() && f.prim[i] != kMiss && std::abs(gt - r.t) <= kFloatTie * r.t + slack) {
                ++st.ties;
                continue;
            } else if (r.hit() && f.prim[i] != kMiss && std::abs(gt - r.t) <= kRelT * r.t + slack) {
                ++st.nearTies;
                continue;
            } else {
                bool graze = false;
                for (int k = 0; k < 4 && !graze; ++k) {
                    const double dx = (k == 0) ? 1e-4 : (k == 1) ? -1e-4 : 0, dy = (k == 2) ? 1e-4 : (k == 3) ? -1e-4 : 0;
                    graze = traceBruteForce(s, eye, pixelDir(b, x + dx, y + dy, w, h)).prim == f.prim[i];
                }
                if (graze) {
                    ++st.grazes;
                    continue;
                }
            }
            ++st.wrong;
            if (st.firstWrong.empty()) {
                char buf[256];
                std::snprintf(buf, sizeof buf, "pixel (%u,%u): gpu prim %u t %.9g, reference prim %u t %.17g", x, y,
                              f.prim[i], f.t[i], r.prim, r.t);
                st.firstWrong = buf;
            }
        }
    (void)diag;
    if (out) *out = std::move(f);
    return st;
}

inline void expectGpu(const GpuStats& st, const char* what, double maxGrazeFraction = 1e-3) {
    std::printf("  [gpu %s] pixels %zu hits %zu same %zu ties %zu near-ties %zu grazes %zu wrong %zu\n", what, st.pixels,
                st.hits, st.same, st.ties, st.nearTies, st.grazes, st.wrong);
    EXPECT_EQ(st.wrong, 0u) << what << ": " << st.firstWrong;
    EXPECT_LE(double(st.grazes), maxGrazeFraction * double(st.pixels) + 1.0) << what;
    EXPECT_LE(double(st.nearTies), maxGrazeFraction * double(st.pixels) + 1.0) << what << ": near ties";
}

}  // namespace gt::stab
