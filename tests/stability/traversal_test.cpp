// Numerical stability, traversal: axis-parallel rays with +0/-0 components, rays through lattice
// points / cell edges / corners, grazing rays and triangles in cell planes, ray start positions,
// degenerate boxes and the loop bound. Every case goes through the uniform grid (with and without
// block skipping), the adaptive grid (CPU traversal: the shaders' algorithm and float arithmetic)
// and, where a camera can express the rays, the GPU; all against the double brute force.
#include "stability/stability_common.h"

namespace gt::stab {
namespace {

// The signed-zero cases' scene and directions, shared with the accuracy report.
using acc::axisDirections;
using acc::axisScene;

TEST(Stability, AxisParallelRaysSignedZeros) {
    const Scene s = axisScene();
    const Grids g = buildGrids(s);
    RayStats st;
    CoverageStats cu, ca;
    Rng r(21);
    const glm::vec3 lo = g.ug.box.lo, hi = g.ug.box.hi, cs = g.ug.cellSize;
    int checked = 0;
    for (const glm::vec3& d : axisDirections()) {
        ASSERT_TRUE(std::signbit(d.x) || std::signbit(d.y) || std::signbit(d.z) || d.x + d.y + d.z > 0);
        for (int i = 0; i < 60; ++i) {
            glm::vec3 o;
            switch (i % 4) {
                case 0: o = r.inBox(lo, hi); break;                              // inside, anywhere
                case 1: o = lo + cs * glm::vec3(glm::ivec3(r.next() % g.ug.res.x, r.next() % g.ug.res.y, r.next() % g.ug.res.z)); break;  // lattice point
                case 2: o = r.inBox(lo, hi) - 3.0f * d * (hi - lo); break;       // outside, pointing in
                default: o = glm::vec3(g.ag.box.lo) + g.ag.subSize * glm::vec3(glm::ivec3(r.next() % g.ag.lattice.x, r.next() % g.ag.lattice.y, r.next() % g.ag.lattice.z));
            }
            checkRay(s, g, o, d, st);
            checkUniformCoverage(g, o, d, cu);
            checkAdaptiveCoverage(g, o, d, ca);
            ++checked;
        }
        // Origins outside the slab of a zero axis miss, whatever the sign of the zero.
        glm::vec3 o = 0.5f * (lo + hi);
        const int zeroAxis = d.x != 0.0f ? 1 : 0;
        o[zeroAxis] = hi[zeroAxis] + cs[zeroAxis];
        const RefHit ref = checkRay(s, g, o, d, st);
        EXPECT_FALSE(ref.hit());
        EXPECT_FALSE(traceUniformCpu(s, g.ug, g.occ, o, d).hit());
        EXPECT_FALSE(traceAdaptiveCpu(s, g.ag, o, d).hit());
        EXPECT_EQ(walkUniformGrid(g.ug, g.occFull, o, d, 0, kInfF, [](const glm::ivec3&, float) { return false; }), 0u);
        EXPECT_EQ(walkAdaptiveGrid(g.ag, o, d, 0, kInfF, [](uint32_t, float) { return false; }), 0u);
    }
    EXPECT_GT(st.hits, uint64_t(checked) / 10);
    expectAgreement(st, "axis-parallel");
    expectCoverage(cu, "axis-parallel uniform walk");
    expectCoverage(ca, "axis-parallel adaptive walk");
}

// GPU: 33x33 images whose centre pixel (sx = sy = 0 exactly) is the axis-parallel ray f, with
// the eye on a lattice point; the other pixels are near-axis rays through the lattice. The sign
// of a zero component in the shader's direction is whatever f + 0·r + 0·u rounds to (a camera
// cannot force -0.0); the CPU test above covers both signs.
TEST(Stability, AxisParallelRaysGpu) {
    const Scene s = axisScene();
    const Grids g = buildGrids(s);
    const glm::vec3 lattice = g.ug.box.lo + g.ug.cellSize * glm::vec3(glm::ivec3(g.ug.res / 2u));
    const struct {
        glm::dvec3 f, up;
    } views[] = {{{1, 0, 0}, {0, 1, 0}}, {{-1, -0.0, 0}, {0, 0, -1}}, {{0, 1, 0}, {0, 0, 1}},
                 {{0, -1, 0}, {1, 0, 0}}, {{0, 0, 1}, {0, 1, 0}}, {{0, -0.0, -1}, {0, -1, 0}}};
    int which = 0;
    for (const auto& v : views) {
        Camera cam;
        cam.eye = glm::dvec3(lattice);
        cam.target = cam.eye + v.f;
        cam.up = v.up;
        cam.fovDeg = 20;
        const Camera::Basis b = cam.basis(33, 33);
        ASSERT_EQ(glm::length(pixelDir(b, 16, 16, 33, 33) - v.f), 0.0);
        // Uniform and adaptive alternately: every direction on one grid, every grid 3 times.
        const GpuStats st = (which++ % 2) ? gpuVsReference(s, g.ag, cam, 33, 33) : gpuVsReference(s, g.ug, cam, 33, 33);
        expectGpu(st, "axis view");
    }
}

TEST(Stability, LatticePointsEdgesCorners) {
    const Scene s = randomSoup(500, 12);
    const Grids g = buildGrids(s);
    RayStats st;
    CoverageStats cu, ca;
    Rng r(22);
    std::vector<glm::vec3> dirs;
    for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
            for (int z = -1; z <= 1; ++z)
                if (x || y || z) dirs.push_back(glm::normalize(glm::vec3(x, y, z)));
    // Directions through cell-diagonals of non-cubic cells: exactly (cs.x, cs.y, cs.z) and
    // (cs.x, cs.y, 0): from a lattice point they pass only through lattice points / cell edges.
    const glm::vec3 cs = g.ug.cellSize;
    dirs.push_back(glm::normalize(cs));
    dirs.push_back(glm::normalize(glm::vec3(-cs.x, cs.y, -cs.z)));
    dirs.push_back(glm::normalize(glm::vec3(cs.x, -cs.y, 0.0f)));
    dirs.push_back(glm::normalize(glm::vec3(2 * cs.x, cs.y, 0.0f)));
    const glm::vec3 sv = g.ag.subSize;
    dirs.push_back(glm::normalize(sv));
    for (int i = 0; i < 40; ++i) {
        const glm::vec3 ou = g.ug.box.lo + cs * glm::vec3(glm::ivec3(r.next() % (g.ug.res.x + 1), r.next() % (g.ug.res.y + 1), r.next() % (g.ug.res.z + 1)));
        const glm::vec3 oa = g.ag.box.lo + sv * glm::vec3(glm::ivec3(r.next() % (g.ag.lattice.x + 1), r.next() % (g.ag.lattice.y + 1), r.next() % (g.ag.lattice.z + 1)));
        // Edge midpoint: lattice point + half a cell on one axis.
        glm::vec3 oe = ou;
        oe[i % 3] += 0.5f * cs[i % 3];
        for (const glm::vec3& d : dirs)
            for (const glm::vec3& o : {ou, oa, oe}) {
                checkRay(s, g, o, d, st);
                checkUniformCoverage(g, o, d, cu);
                checkAdaptiveCoverage(g, o, d, ca);
            }
    }
    // The main diagonals of the grid box, corner to corner, from outside through the corners.
    const glm::vec3 lo = g.ug.box.lo, hi = g.ug.box.hi;
    for (int c = 0; c < 8; ++c) {
        const glm::vec3 from((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
        const glm::vec3 to((c & 1) ? lo.x : hi.x, (c & 2) ? lo.y : hi.y, (c & 4) ? lo.z : hi.z);
        const glm::vec3 d = glm::normalize(to - from);
        for (const glm::vec3& o : {from, from - d}) {
            checkRay(s, g, o, d, st);
            checkUniformCoverage(g, o, d, cu);
            checkAdaptiveCoverage(g, o, d, ca);
        }
    }
    expectAgreement(st, "lattice");
    expectCoverage(cu, "lattice uniform walk");
    expectCoverage(ca, "lattice adaptive walk");
}

// The tie rule, explicitly: a ray through a cell corner visits, in order, the cells that meet
// there in the order z, then y, then x steps (docs/traversal.md).
TEST(Stability, TieRuleOrderAtCorner) {
    Scene s = emptyScene();
    // 8 triangles at the corners of [0,8]^3 so the box is about [0,8]^3; lambda picks 8^3 cells.
    for (int c = 0; c < 8; ++c) {
        const glm::vec3 p((c & 1) ? 8.f : 0.f, (c & 2) ? 8.f : 0.f, (c & 4) ? 8.f : 0.f);
        const glm::vec3 in = glm::vec3(4.0f) + 0.999f * (p - glm::vec3(4.0f));
        s.addTriangle(p, in + glm::vec3(0.001f, 0, 0), in + glm::vec3(0, 0.001f, 0), 0);
    }
    GridBuildOptions uo;
    uo.lambda = 512.0 / 8.0;
    const Grids g = buildGrids(s, uo);
    ASSERT_EQ(g.ug.res, glm::uvec3(8));
    // Through the corner between cells (2,2,2) and (3,3,3): from the centre of (2,2,2) along
    // (1,1,1). Whether the boundary distances tie exactly in float depends on the rounding of
    // the planes; with a power-of-two-free box they need not, so check the corner cells only
    // via the walk order rule where ties are exact: an origin on the lattice (tNext all equal).
    const glm::vec3 o = g.ug.box.lo + g.ug.cellSize * glm::vec3(2.0f);
    const glm::vec3 d(1.0f, 1.0f, 1.0f);  // unnormalized: all three tNext equal iff cs equal
    std::vector<glm::ivec3> cells;
    walkUniformGrid(g.ug, g.occFull, o, d, 0, kInfF, [&](const glm::ivec3& c, float) {
        cells.push_back(c);
        return cells.size() >= 4;
    });
    ASSERT_GE(cells.size(), 4u);
    const float cx = g.ug.cellSize.x, cy = g.ug.cellSize.y, cz = g.ug.cellSize.z;
    if (cx == cy && cy == cz) {
        // Exact tie at every corner: z steps first, then y, then x.
        EXPECT_EQ(cells[0], glm::ivec3(2, 2, 2));
        EXPECT_EQ(cells[1], glm::ivec3(2, 2, 3));
        EXPECT_EQ(cells[2], glm::ivec3(2, 3, 3));
        EXPECT_EQ(cells[3], glm::ivec3(3, 3, 3));
    } else {
        std::printf("  cell sizes differ in float (%.9g %.9g %.9g): tie order not exercised exactly\n", cx, cy, cz);
    }
    RayStats st;
    CoverageStats cu, ca;
    checkRay(s, g, o, glm::normalize(d), st);
    checkUniformCoverage(g, o, d, cu);
    checkAdaptiveCoverage(g, o, d, ca);
    expectAgreement(st, "tie rule");
    expectCoverage(cu, "tie rule uniform");
    expectCoverage(ca, "tie rule adaptive");
}

// GPU: the eye on a lattice point, looking along diagonals; the centre pixel is the exact
// diagonal through lattice points, the others pass near cell edges.
TEST(Stability, LatticeDiagonalsGpu) {
    const Scene s = randomSoup(500, 12);
    const Grids g = buildGrids(s);
    const glm::dvec3 eyeU = glm::dvec3(g.ug.box.lo + g.ug.cellSize * glm::vec3(glm::ivec3(g.ug.res / 4u)));
    const glm::dvec3 eyeA = glm::dvec3(g.ag.box.lo + g.ag.subSize * glm::vec3(glm::ivec3(g.ag.lattice / 4u)));
    Camera cam;
    cam.fovDeg = 30;
    cam.eye = eyeU;
    cam.target = eyeU + glm::dvec3(1, 1, 1);
    cam.up = {0, 1, 0};
    expectGpu(gpuVsReference(s, g.ug, cam, 33, 33), "uniform lattice diagonal (1,1,1)");
    cam.eye = eyeA;
    cam.target = eyeA + glm::dvec3(g.ag.subSize);
    expectGpu(gpuVsReference(s, g.ag, cam, 33, 33), "adaptive lattice diagonal (sub-voxel diagonal)");
}

// Scene with triangles lying exactly in cell planes of a given grid (and the same box and
// resolution, so the planes stay planes of the rebuilt grid), plus triangles on the scene
// bounds' faces (the grid box is padded outward, so these lie just inside the first cell).
struct PlaneScene {
    Scene scene;
    std::vector<float> planes[3];
};

PlaneScene planeScene(bool adaptive) {
    auto frame = [](Scene& s) {
        // Faces of the bounds [-1,1]^3: a quad on each of the six faces.
        for (float f : {-1.0f, 1.0f}) {
            addQuad(s, {f, -1, -1}, {f, 1, -1}, {f, 1, 1}, {f, -1, 1});
            addQuad(s, {-1, f, -1}, {-1, f, 1}, {1, f, 1}, {1, f, -1});
            addQuad(s, {-1, -1, f}, {1, -1, f}, {1, 1, f}, {-1, 1, f});
        }
    };
    Scene base = emptyScene("planes");
    frame(base);
    // Placeholder filler (same count and similar size as the plane triangles that replace it).
    Scene first = base;
    Rng r(5);
    const int kPlaneTris = 240;
    for (int i = 0; i < kPlaneTris; ++i) {
        const glm::vec3 c = r.inBox(glm::vec3(-0.9f), glm::vec3(0.9f));
        first.addTriangle(c, c + glm::vec3(0.2f, 0, 0), c + glm::vec3(0, 0.2f, 0), 0);
    }
    PlaneScene ps;
    const Grids g0 = buildGrids(first);
    const glm::vec3 lo = adaptive ? g0.ag.box.lo : g0.ug.box.lo;
    const glm::vec3 cs = adaptive ? g0.ag.subSize : g0.ug.cellSize;
    const glm::uvec3 n = adaptive ? g0.ag.lattice : g0.ug.res;
    ps.scene = base;
    Rng r2(6);
    for (int i = 0; i < kPlaneTris; ++i) {
        const int axis = i % 3;
        const uint32_t k = 1 + r2.next() % (n[axis] - 1);
        const float plane = lo[axis] + float(k) * cs[axis];
        ps.planes[axis].push_back(plane);
        glm::vec3 a = r2.inBox(glm::vec3(-0.8f), glm::vec3(0.6f)), b = a, c = a;
        a[axis] = b[axis] = c[axis] = plane;
        b[(axis + 1) % 3] += 0.3f;
        c[(axis + 2) % 3] += 0.3f;
        ps.scene.addTriangle(a, b, c, 0);
    }
    return ps;
}

void grazingCase(bool adaptive) {
    const PlaneScene ps = planeScene(adaptive);
    const Scene& s = ps.scene;
    const Grids g = buildGrids(s);
    // The rebuilt grid has the same planes (box from the frame, same triangle count / sizes).
    const Grids g0 = buildGrids(s);
    RayStats st;
    CoverageStats cu, ca;
    Rng r(31);
    const glm::vec3 lo = adaptive ? g.ag.box.lo : g.ug.box.lo;
    const glm::vec3 cs = adaptive ? g.ag.subSize : g.ug.cellSize;
    for (int i = 0; i < 1500; ++i) {
        const int axis = i % 3;
        const std::vector<float>& pl = ps.planes[axis];
        const float plane = (i % 5 == 0) ? (i % 2 ? -1.0f : 1.0f) : pl[r.next() % pl.size()];
        glm::vec3 o = r.inBox(glm::vec3(-1.2f), glm::vec3(1.2f));
        o[axis] = plane;
        glm::vec3 d = r.dir();
        switch (i % 4) {
            case 0: d[axis] = 0.0f; break;                               // in the plane, +0
            case 1: d[axis] = -0.0f; break;                              // in the plane, -0
            case 2: d[axis] = std::copysign(1e-7f, d[axis]); break;      // almost in the plane
            default: break;                                              // through the plane
        }
        if (glm::length(d) == 0.0f) continue;
        d = glm::normalize(d);
        if (i % 4 < 2) d[axis] = (i % 4) ? -0.0f : 0.0f;  // normalize keeps the zero; make its sign certain
        checkRay(s, g, o, d, st);
        // Rays aimed at the plane triangles from off the plane.
        const glm::uvec3 tri = s.triangles[12 + r.next() % (s.triangles.size() - 12)];
        const glm::vec3 target = (s.vertices[tri.x] + s.vertices[tri.y] + s.vertices[tri.z]) / 3.0f;
        const glm::vec3 o2 = r.inBox(glm::vec3(-0.95f), glm::vec3(0.95f));
        if (glm::length(target - o2) > 1e-3f) checkRay(s, g, o2, glm::normalize(target - o2), st);
        if (i % 3 == 0) {
            checkUniformCoverage(g, o, d, cu);
            checkAdaptiveCoverage(g, o, d, ca);
        }
    }
    (void)lo;
    (void)cs;
    (void)g0;
    // Rays running inside planes that hold triangles graze edges by design: more grazes allowed,
    // each one still confirmed by a nudged reference ray.
    expectAgreement(st, adaptive ? "grazing (adaptive lattice planes)" : "grazing (uniform cell planes)", 5e-2);
    expectCoverage(cu, "grazing uniform walk");
    expectCoverage(ca, "grazing adaptive walk");
}

TEST(Stability, GrazingRaysAndTrianglesInUniformCellPlanes) { grazingCase(false); }
TEST(Stability, GrazingRaysAndTrianglesInAdaptiveLatticePlanes) { grazingCase(true); }

// GPU: looking at the plane scene from inside, the eye on a cell plane so rows of pixels run
// along the plane.
TEST(Stability, GrazingGpu) {
    const PlaneScene ps = planeScene(false);
    const Grids g = buildGrids(ps.scene);
    Camera cam;
    cam.eye = glm::dvec3(0.05, double(ps.planes[1][0]), 0.9);
    cam.target = cam.eye + glm::dvec3(0, 0, -1);
    cam.fovDeg = 70;
    expectGpu(gpuVsReference(ps.scene, g.ug, cam, 48, 33), "grazing uniform", 5e-3);
    expectGpu(gpuVsReference(ps.scene, g.ag, cam, 48, 33), "grazing adaptive", 5e-3);
}

TEST(Stability, RayStartPositions) {
    const Scene s = randomSoup(800, 13);
    const Grids g = buildGrids(s);
    const Bounds box = g.ug.box;
    const glm::vec3 lo = box.lo, hi = box.hi;
    RayStats st;
    CoverageStats cu, ca;
    Rng r(41);
    int consistent = 0, compared = 0;
    for (int i = 0; i < 400; ++i) {
        const glm::vec3 p = r.inBox(glm::vec3(-0.9f), glm::vec3(0.9f));
        const glm::vec3 d = r.dir();
        // Where the line through p leaves the box backwards (double).
        const Segment sg = clipSegment(box, p, -d, 0.0, 1e30);
        const float back = float(sg.t1);
        // Origins along the line: far outside, just outside, inside (between the box and p).
        // The float origins sit within an ulp of the line, not on it.
        struct Start {
            glm::vec3 o;
            float s;
        };
        std::vector<Start> starts;
        for (float f : {3.0f, 1.01f, 0.5f, 0.1f, 0.0f}) starts.push_back({p - (f * back) * d, f * back});
        // Exactly on the boundary: snap the box-entry point's exit axis coordinate onto the face.
        glm::vec3 ob = p - back * d;
        int axis = 0;
        for (int k = 1; k < 3; ++k)
            if (std::abs(sg.d[k]) > 0 && std::abs((d[k] < 0 ? hi[k] : lo[k]) - ob[k]) < std::abs((d[axis] < 0 ? hi[axis] : lo[axis]) - ob[axis])) axis = k;
        ob[axis] = d[axis] < 0 ? hi[axis] : lo[axis];
        starts.push_back({ob, back});
        // Same line, same hit, t shifted by the start offset: starts before the hit only.
        const CpuHit u0 = traceUniformCpu(s, g.ug, g.occ, starts[0].o, d);
        for (const Start& sp : starts) {
            checkRay(s, g, sp.o, d, st);
            checkUniformCoverage(g, sp.o, d, cu);
            checkAdaptiveCoverage(g, sp.o, d, ca);
            const double expect = double(u0.t) - (double(starts[0].s) - double(sp.s));
            if (!u0.hit() || expect < 1e-3) continue;
            for (const CpuHit& h : {traceUniformCpu(s, g.ug, g.occ, sp.o, d), traceAdaptiveCpu(s, g.ag, sp.o, d)}) {
                ++compared;
                const bool ok = h.hit() && std::abs(double(h.t) - expect) <= 1e-5 * (1.0 + std::abs(expect));
                consistent += ok;
                if (!ok) ADD_FAILURE() << "start " << sp.s << " on the line of " << fmtRay(starts[0].o, d) << ": prim " << h.prim
                                       << " t " << h.t << ", expected prim " << u0.prim << " t " << expect;
            }
        }
        // Behind: outside, pointing away from the box: no walk, no hit.
        const glm::vec3 ob2 = p - (1.5f * back) * d;
        const glm::vec3 away = -d;
        EXPECT_EQ(walkUniformGrid(g.ug, g.occFull, ob2, away, 0, kInfF, [](const glm::ivec3&, float) { return false; }), 0u);
        EXPECT_EQ(walkAdaptiveGrid(g.ag, ob2, away, 0, kInfF, [](uint32_t, float) { return false; }), 0u);
        EXPECT_FALSE(checkRay(s, g, ob2, away, st).hit());
    }
    std::printf("  same line, different starts: %d of %d consistent\n", consistent, compared);
    EXPECT_EQ(consistent, compared);
    expectAgreement(st, "start positions");
    expectCoverage(cu, "start positions uniform walk");
    expectCoverage(ca, "start positions adaptive walk");
}

TEST(Stability, DegenerateBoxes) {
    // All triangles in one plane (zero thickness on z).
    {
        Scene s = emptyScene("flat");
        Rng r(51);
        for (int i = 0; i < 400; ++i) {
            const glm::vec3 c(r.range(-1, 1), r.range(-1, 1), 0.25f);
            s.addTriangle(c, c + glm::vec3(r.range(-.2f, .2f), r.range(-.2f, .2f), 0), c + glm::vec3(r.range(-.2f, .2f), r.range(-.2f, .2f), 0), 0);
        }
        const Grids g = buildGrids(s);
        EXPECT_GT(g.ug.box.hi.z, g.ug.box.lo.z);
        RayStats st;
        CoverageStats cu, ca;
        for (int i = 0; i < 3000; ++i) {
            const glm::vec3 o = (i % 3 == 0) ? glm::vec3(r.range(-1, 1), r.range(-1, 1), 0.25f)   // in the plane
                                             : r.inBox(glm::vec3(-2), glm::vec3(2));
            glm::vec3 d = r.dir();
            if (i % 3 == 0) d.z = (i % 2) ? -0.0f : 0.0f;
            if (glm::length(d) < 1e-3f) continue;
            d = glm::normalize(d);
            if (i % 3 == 0) d.z = (i % 2) ? -0.0f : 0.0f;
            checkRay(s, g, o, d, st);
            if (i % 10 == 0) {
                checkUniformCoverage(g, o, d, cu);
                checkAdaptiveCoverage(g, o, d, ca);
            }
        }
        expectAgreement(st, "flat scene");
        expectCoverage(cu, "flat uniform");
        expectCoverage(ca, "flat adaptive");
        Camera cam;
        cam.eye = {0.1, 0.2, 2.0};
        cam.target = {0, 0, 0.25};
        expectGpu(gpuVsReference(s, g.ug, cam, 32, 32), "flat uniform");
        expectGpu(gpuVsReference(s, g.ag, cam, 32, 32), "flat adaptive");
    }
    // A single triangle; and a one-cell grid / one-voxel adaptive grid.
    for (int oneCell = 0; oneCell < 2; ++oneCell) {
        Scene s = emptyScene("single");
        s.addTriangle({-1, -1, 0.5f}, {1, -1, -0.5f}, {0, 1, 0}, 0);
        if (oneCell) {
            Rng r(52);
            for (int i = 0; i < 30; ++i) {
                const glm::vec3 c = r.inBox(glm::vec3(-1), glm::vec3(1));
                s.addTriangle(c, c + r.inBox(glm::vec3(-.3f), glm::vec3(.3f)), c + r.inBox(glm::vec3(-.3f), glm::vec3(.3f)), 0);
            }
        }
        GridBuildOptions uo;
        AdaptiveBuildOptions ao;
        if (oneCell) {
            uo.lambda = 1e-6;
            ao.maxPerVoxel = 1000;
        }
        const Grids g = buildGrids(s, uo, ao);
        if (oneCell) {
            EXPECT_EQ(g.ug.res, glm::uvec3(1));
            EXPECT_EQ(g.ag.voxels.size(), 1u);
        }
        RayStats st;
        CoverageStats cu, ca;
        Rng r(53);
        for (int i = 0; i < 2000; ++i) {
            const glm::vec3 o = r.inBox(glm::vec3(-2), glm::vec3(2));
            const glm::vec3 tgt = r.inBox(glm::vec3(-1), glm::vec3(1));
            if (glm::length(tgt - o) < 1e-3f) continue;
            const glm::vec3 d = (i % 2) ? glm::normalize(tgt - o) : r.dir();
            checkRay(s, g, o, d, st);
            if (i % 10 == 0) {
                checkUniformCoverage(g, o, d, cu);
                checkAdaptiveCoverage(g, o, d, ca);
            }
        }
        expectAgreement(st, oneCell ? "one-cell grid" : "single triangle");
        expectCoverage(cu, "degenerate uniform");
        expectCoverage(ca, "degenerate adaptive");
        Camera cam = Camera::defaultFor(s.bounds(), 32, 32);
        expectGpu(gpuVsReference(s, oneCell ? g.ag : g.ag, cam, 32, 32), oneCell ? "one voxel adaptive" : "single triangle adaptive");
        expectGpu(gpuVsReference(s, g.ug, cam, 32, 32), oneCell ? "one cell uniform" : "single triangle uniform");
    }
}

TEST(Stability, EmptyScene) {
    const Scene s = emptyScene("empty");
    const Grids g = buildGrids(s);
    Rng r(61);
    for (int i = 0; i < 500; ++i) {
        const glm::vec3 o = r.inBox(glm::vec3(-2), glm::vec3(2)), d = r.dir();
        EXPECT_FALSE(traceUniformCpu(s, g.ug, g.occ, o, d).hit());
        EXPECT_FALSE(traceAdaptiveCpu(s, g.ag, o, d).hit());
        EXPECT_FALSE(traceBruteForce(s, glm::dvec3(o), glm::dvec3(d)).hit());
        EXPECT_LT(walkUniformGrid(g.ug, g.occFull, o, d, 0, kInfF, [](const glm::ivec3&, float) { return false; }), uniformGridStepBound(g.ug));
        EXPECT_LT(walkAdaptiveGrid(g.ag, o, d, 0, kInfF, [](uint32_t, float) { return false; }), adaptiveGridStepBound(g.ag));
    }
    // The GPU renders the empty scene without error: every pixel a miss.
    Camera cam;
    cam.eye = {0, 0, 3};
    cam.target = {0, 0, 0};
    TraceOptions opt;
    opt.width = 16;
    opt.height = 16;
    for (int adaptive = 0; adaptive < 2; ++adaptive) {
        const test::GpuFrame f = adaptive ? test::renderOnGpu(s, g.ag, cam, opt) : test::renderOnGpu(s, g.ug, cam, opt);
        ASSERT_EQ(f.prim.size(), 256u);
        for (size_t i = 0; i < f.prim.size(); ++i) {
            EXPECT_EQ(f.prim[i], kMiss) << "pixel " << i;
            EXPECT_TRUE(std::isinf(f.t[i])) << "pixel " << i;
        }
    }
}

// The loop bound: a complete walk needs at most nx+ny+nz-2 cells (each step changes one
// coordinate by one), so nx+ny+nz+3 (Lx+Ly+Lz+3) is never reached. Worst cases: corner-to-corner
// diagonals, diagonals a hair off the lattice, long axis-parallel rays, in fine and flat grids;
// checkRay enforces the same for every ray of the other tests.
TEST(Stability, LoopBoundNeverExceeded) {
    struct Case {
        Scene s;
        GridBuildOptions uo;
    };
    std::vector<Case> cases;
    cases.push_back({randomSoup(3000, 71, 0.05f), {}});
    {
        GridBuildOptions fine;
        fine.lambda = 40;
        cases.push_back({randomSoup(1500, 72, 0.05f), fine});
    }
    {
        Scene flat = emptyScene("flat");
        Rng r(73);
        for (int i = 0; i < 1000; ++i) {
            const glm::vec3 c(r.range(-1, 1), 0.0f, r.range(-1, 1));
            flat.addTriangle(c, c + glm::vec3(0.02f, 0, 0), c + glm::vec3(0, 0, 0.02f), 0);
        }
        cases.push_back({flat, {}});
    }
    for (const Case& c : cases) {
        const Grids g = buildGrids(c.s, c.uo);
        const uint32_t fullU = g.ug.res.x + g.ug.res.y + g.ug.res.z - 2;
        const uint32_t fullA = g.ag.lattice.x + g.ag.lattice.y + g.ag.lattice.z - 2;
        RayStats st;
        Rng r(74);
        uint32_t worstU = 0, worstA = 0;
        auto walk = [&](const glm::vec3& o, const glm::vec3& d) {
            const uint32_t nu = walkUniformGrid(g.ug, g.occFull, o, d, 0, kInfF, [](const glm::ivec3&, float) { return false; });
            const uint32_t nb = walkUniformGrid(g.ug, g.occ, o, d, 0, kInfF, [](const glm::ivec3&, float) { return false; });
            const uint32_t nr = walkUniformGrid(g.ug, g.occRadii, o, d, 0, kInfF, [](const glm::ivec3&, float) { return false; });
            EXPECT_LE(nr, nb) << "empty radii took more steps " << fmtRay(o, d);
            const uint32_t na = walkAdaptiveGrid(g.ag, o, d, 0, kInfF, [](uint32_t, float) { return false; });
            EXPECT_LE(nu, fullU) << fmtRay(o, d);
            EXPECT_LE(nb, fullU) << fmtRay(o, d);
            EXPECT_LE(na, fullA) << fmtRay(o, d);
            worstU = std::max(worstU, nu);
            worstA = std::max(worstA, na);
        };
        const glm::vec3 lo = g.ug.box.lo, hi = g.ug.box.hi;
        for (int cc = 0; cc < 8; ++cc) {
            const glm::vec3 from((cc & 1) ? hi.x : lo.x, (cc & 2) ? hi.y : lo.y, (cc & 4) ? hi.z : lo.z);
            const glm::vec3 to = lo + hi - from;
            const glm::vec3 d = glm::normalize(to - from);
            walk(from, d);
            walk(from - 0.5f * d, d);
            for (int k = 0; k < 50; ++k) {
                const glm::vec3 jitter = 1e-6f * r.dir();
                walk(from + jitter * (hi - lo), glm::normalize(d + 1e-5f * r.dir()));
            }
            checkRay(c.s, g, from - 0.5f * d, d, st);
        }
        for (int k = 0; k < 3; ++k) {
            glm::vec3 d(0.0f);
            d[k] = 1;
            walk(lo, d);
            walk(0.5f * (lo + hi) - d * (hi - lo), d);
        }
        std::printf("  res %u %u %u: uniform worst %u (full walk %u, bound %u); lattice %u %u %u: adaptive worst %u (full %u, bound %u)\n",
                    g.ug.res.x, g.ug.res.y, g.ug.res.z, worstU, fullU, uniformGridStepBound(g.ug), g.ag.lattice.x,
                    g.ag.lattice.y, g.ag.lattice.z, worstA, fullA, adaptiveGridStepBound(g.ag));
        expectAgreement(st, "loop bound diagonals");
    }
}

}  // namespace
}  // namespace gt::stab
