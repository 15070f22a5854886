// The GPU traversal against the oracle (brute force over all triangles, double precision) on
// every procedural scene: the same triangle on >= 99.99 % of pixels, every disagreement a
// genuine near-tie, and t within a stated relative tolerance.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "accel/uniform_grid.h"
#include "reference/brute_force.h"
#include "render/gpu_fixture.h"
#include "scene/procedural.h"

namespace gt::test {
namespace {

// Tolerances (README "Tolerances"): t agrees to 1e-4 relative (plus 1e-6 of the scene diagonal
// absolute, for hits near the eye); a disagreement is a near-tie when both hit at t equal to
// 1e-4 relative (coplanar / shared-edge triangles), or when nudging the ray by 1e-4 of a pixel
// makes the reference see the GPU's answer (a graze along an edge or silhouette).
constexpr double kRelT = 1e-4;
// Two surfaces at the same depth to float precision (8 ulps): no single-precision tracer can
// order them (where an arena's mast meets its floor, say), so either answer is right.
constexpr double kFloatTie = 1e-6;

struct Comparison {
    size_t pixels = 0, samePrim = 0, floatTies = 0, nearTies = 0, genuine = 0, tOff = 0;
    double worstRelT = 0;
};

Comparison compare(const Scene& scene, const Camera& cam, uint32_t w, uint32_t h, const GpuFrame& g,
                   const std::vector<RefHit>& ref) {
    Comparison c;
    const double diag = glm::length(glm::dvec3(scene.bounds().extent()));
    const Camera::Basis b = cam.basis(w, h);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            ++c.pixels;
            const RefHit& r = ref[i];
            const uint32_t gp = g.prim[i];
            if (gp == r.prim) {
                ++c.samePrim;
                if (r.hit()) {
                    const double err = std::abs(double(g.t[i]) - r.t);
                    c.worstRelT = std::max(c.worstRelT, err / r.t);
                    if (err > kRelT * r.t + 1e-6 * diag) ++c.tOff;
                } else if (!std::isinf(g.t[i])) {
                    ++c.tOff;
                }
                continue;
            }
            // Disagreement: a float-precision depth tie, or a near-tie in depth?
            if (r.hit() && gp != 0xFFFFFFFFu && std::abs(double(g.t[i]) - r.t) <= kFloatTie * r.t) {
                ++c.floatTies;
                continue;
            }
            if (r.hit() && gp != 0xFFFFFFFFu && std::abs(double(g.t[i]) - r.t) <= kRelT * r.t + 1e-6 * diag) {
                if (++c.nearTies <= 3)
                    std::printf("  near-tie at (%u,%u): gpu prim %u t %.9g, reference prim %u t %.9g\n", x, y, gp,
                                double(g.t[i]), r.prim, r.t);
                continue;
            }
            // Graze: does a slightly nudged reference ray give the GPU's answer?
            bool tie = false;
            for (int k = 0; k < 8 && !tie; ++k) {
                const double ang = k * M_PI / 4, eps = 1e-4;
                const double sx = 2.0 * (x + 0.5 + eps * std::cos(ang)) / w - 1.0;
                const double sy = 1.0 - 2.0 * (y + 0.5 + eps * std::sin(ang)) / h;
                const glm::dvec3 d = glm::normalize(b.f + sx * b.r + sy * b.u);
                tie = traceBruteForce(scene, cam.eye, d).prim == gp;
            }
            if (tie) {
                ++c.nearTies;
            } else {
                ++c.genuine;
                if (c.genuine <= 5)
                    std::printf("  mismatch at (%u,%u): gpu prim %u t %.9g, reference prim %u t %.9g\n", x, y, gp,
                                double(g.t[i]), r.prim, r.t);
            }
        }
    return c;
}

enum class Grid { Uniform, Adaptive, AdaptiveUnexpanded };  // the last: voxel expansion off

void expectAgreement(const Scene& scene, const Camera& cam, uint32_t w, uint32_t h, const TraceOptions& base,
                     Grid kind = Grid::Uniform) {
    TraceOptions opt = base;
    opt.width = w;
    opt.height = h;
    AdaptiveBuildOptions ao;
    if (kind == Grid::AdaptiveUnexpanded) ao.expandLayers = 0;
    const GpuFrame g = kind == Grid::Uniform ? renderOnGpu(scene, buildUniformGrid(scene, {}), cam, opt)
                                             : renderOnGpu(scene, buildAdaptiveGrid(scene, ao), cam, opt);
    std::printf("  [%s grid]\n", kind == Grid::Uniform ? "uniform" : kind == Grid::Adaptive ? "adaptive" : "adaptive, unexpanded");
    const std::vector<RefHit> ref = renderBruteForce(scene, cam, w, h);
    const Comparison c = compare(scene, cam, w, h, g, ref);
    std::printf("  %s: %zu px, same triangle %zu, float-precision depth ties %zu, near-ties %zu, genuine %zu, "
                "t off %zu, worst rel t %.2e\n",
                scene.name.c_str(), c.pixels, c.samePrim, c.floatTies, c.nearTies, c.genuine, c.tOff, c.worstRelT);
    EXPECT_EQ(c.genuine, 0u) << "GPU hits that are not near-ties of the reference";
    EXPECT_GE(double(c.samePrim + c.floatTies), 0.9999 * c.pixels - 1.0)
        << "fewer than 99.99 % of pixels hit the same triangle (or one at the same depth to float precision)";
    EXPECT_LE(double(c.floatTies), 0.002 * c.pixels) << "too many float-precision depth ties";
    EXPECT_EQ(c.tOff, 0u) << "hit distances beyond the tolerance";
}

class GpuVsReference : public ::testing::TestWithParam<const char*> {};

TEST_P(GpuVsReference, DefaultCameraPrimaryHitsMatch) {
    const Scene scene = makeProceduralScene(GetParam());
    const Camera cam = Camera::defaultFor(scene.bounds(), 160, 120);
    expectAgreement(scene, cam, 160, 120, TraceOptions{});
}

TEST_P(GpuVsReference, AdaptiveGridDefaultCameraMatches) {
    const Scene scene = makeProceduralScene(GetParam());
    const Camera cam = Camera::defaultFor(scene.bounds(), 160, 120);
    expectAgreement(scene, cam, 160, 120, TraceOptions{}, Grid::Adaptive);
}

TEST_P(GpuVsReference, AdaptiveGridCameraInsideMatches) {
    const Scene scene = makeProceduralScene(GetParam());
    const Bounds box = scene.bounds();
    Camera cam;
    cam.target = glm::dvec3(box.center());
    cam.eye = glm::dvec3(box.hi.x - 0.1 * box.extent().x, box.center().y, box.center().z - 0.021 * box.extent().z);
    cam.fovDeg = 70;
    expectAgreement(scene, cam, 96, 96, TraceOptions{}, Grid::Adaptive);
    expectAgreement(scene, cam, 96, 96, TraceOptions{}, Grid::AdaptiveUnexpanded);
}

TEST_P(GpuVsReference, LeanLoopMatches) {
    const Scene scene = makeProceduralScene(GetParam());
    const Camera cam = Camera::defaultFor(scene.bounds(), 160, 120);
    TraceOptions o;
    o.flatLoop = 2;
    expectAgreement(scene, cam, 160, 120, o);
}

TEST_P(GpuVsReference, CameraInsideMatches) {
    // Eye inside the box, 10 % in from one end, looking at the centre.
    const Scene scene = makeProceduralScene(GetParam());
    const Bounds box = scene.bounds();
    Camera cam;
    cam.target = glm::dvec3(box.center());
    cam.eye = glm::dvec3(box.lo.x + 0.1 * box.extent().x, box.center().y, box.center().z + 0.013 * box.extent().z);
    cam.fovDeg = 60;
    expectAgreement(scene, cam, 96, 96, TraceOptions{});
}

// The benchmark's yardstick kernel (shaders/baseline.comp) is held to the same oracle, so the
// floor it measures is a correct tracer's.
TEST_P(GpuVsReference, BaselineKernelMatches) {
    const Scene scene = makeProceduralScene(GetParam());
    const Camera cam = Camera::defaultFor(scene.bounds(), 160, 120);
    TraceOptions o;
    o.baseline = true;
    expectAgreement(scene, cam, 160, 120, o);
    o.baselineWoop = true;  // with the watertight test
    o.inlineTriangles = false;
    expectAgreement(scene, cam, 160, 120, o);
}

INSTANTIATE_TEST_SUITE_P(Procedural, GpuVsReference,
                         ::testing::Values("cornell", "sphereflake:2", "teapot-stadium:4096", "random:4000:3"),
                         [](const auto& info) {
                             std::string n = info.param;
                             for (char& ch : n)
                                 if (!isalnum(ch)) ch = '_';
                             return n;
                         });

// Every schedule / cache / insertion variant gives exactly the same hits.
TEST(GpuVariants, AllVariantsAgreeExactly) {
    const Scene scene = makeProceduralScene("random:3000:9");
    const Camera cam = Camera::defaultFor(scene.bounds(), 72, 56);
    TraceOptions base;
    base.width = 72;
    base.height = 56;
    const UniformGrid exact = buildUniformGrid(scene, {});
    GridBuildOptions bbox;
    bbox.exactInsertion = false;
    const UniformGrid loose = buildUniformGrid(scene, bbox);
    const GpuFrame ref = renderOnGpu(scene, exact, cam, base);
    for (int variant = 0; variant < 22; ++variant) {
        TraceOptions o = base;
        if (variant >= 19) o.flatLoop = 2;  // the lean loop (20: persistent, shared cache; 21: no block skipping)
        if (variant == 21) o.blockSkip = 0;
        if (variant == 16) o.lateBary = true;  // barycentrics once after the walk
        if (variant == 17) o.lateBary = true, o.persistent = true;
        if (variant == 18) o.lateBary = true, o.flatLoop = 1;
        if (variant == 6) o.inlineTriangles = false;
        if (variant >= 10) o.eagerCells = true;  // cell ranges loaded with the block bits
        if (variant >= 10) o.mailbox = variant == 10 ? 4 : 8;  // repeats of a triangle skipped
        if (variant == 12) o.inlineTriangles = false;
        if (variant >= 13 && variant < 16) o.emptyRadii = true;  // cubes of empty blocks crossed in one step
        if (variant == 14) o.macroShift = 0, o.mailbox = 4;
        if (variant == 15) o.preciseShear = false;  // lavapipe does not fuse them: same bits
        if (variant == 7) o.refsPerIter = 3;
        if (variant >= 8 && variant != 10 && variant < 16) o.flatLoop = 1;
        if (variant >= 19) o.eagerCells = false, o.mailbox = variant == 19 ? 0 : 4;  // one loop for tests and steps
        if (variant == 9) o.refsPerIter = 2;
        o.persistent = variant & 1;
        o.sharedCache = variant & 2;
        if (variant == 5) o.groupsX = 3, o.groupsY = 2;
        if (variant == 4) o.sharedBytes = 64;  // forces a coarse occupancy level
        if (variant >= 13 && variant < 16) o.sharedCache = false;  // radii are not cached in shared memory
        const GpuFrame g = renderOnGpu(scene, variant == 3 ? loose : exact, cam, o);
        size_t diff = 0;
        for (size_t i = 0; i < ref.prim.size(); ++i) diff += (g.prim[i] != ref.prim[i]) || (g.t[i] != ref.t[i]);
        EXPECT_EQ(diff, 0u) << "variant " << variant;
        EXPECT_EQ(g.color, ref.color) << "variant " << variant;
    }
}

// Adaptive grid: map and tree lookups, shared cache on/off, both schedules: identical hits.
TEST(GpuVariants, AdaptiveVariantsAgreeExactly) {
    const Scene scene = makeProceduralScene("teapot-stadium:4096");
    Camera cam;
    cam.eye = {0.0, 1.5, 4.0};
    cam.target = {0.0, 0.8, 0.0};
    TraceOptions base;
    base.width = 64;
    base.height = 48;
    const AdaptiveGrid grid = buildAdaptiveGrid(scene, {});
    AdaptiveBuildOptions refined;
    refined.refineStepCost = 0.5;
    const AdaptiveGrid refinedGrid = buildAdaptiveGrid(scene, refined);
    AdaptiveBuildOptions plain;
    plain.expandLayers = 0;  // voxels walked by their own boxes
    const AdaptiveGrid plainGrid = buildAdaptiveGrid(scene, plain);
    EXPECT_GT(grid.stats.expandedVoxels, 0.0) << "the default build should expand voxels";
    EXPECT_GT(refinedGrid.stats.voxels, grid.stats.voxels) << "refinement below K should split some voxels";
    const GpuFrame ref = renderOnGpu(scene, buildUniformGrid(scene, {}), cam, base);
    size_t hits = 0;
    for (uint32_t p : ref.prim) hits += p != 0xFFFFFFFFu;
    EXPECT_GT(hits, ref.prim.size() / 10) << "camera should see the knot";
    for (int variant = 0; variant < 16; ++variant) {
        TraceOptions o = base;
        o.treeLookup = variant & 1;
        o.sharedCache = variant & 2;
        o.persistent = variant & 4;
        o.flatLoop = (variant & 8) ? 1 : 0;
        o.mailbox = (variant % 3) * 4;  // 0, 4, 8: repeats of a triangle skipped
        o.lateBary = variant % 3 != 2;
        if (!o.treeLookup && !grid.hasMap()) continue;
        const AdaptiveGrid& which = (variant & 8) && (variant & 1) ? refinedGrid : variant % 3 == 0 ? plainGrid : grid;
        const GpuFrame g = renderOnGpu(scene, which, cam, o);
        size_t diff = 0;
        for (size_t i = 0; i < ref.prim.size(); ++i) diff += (g.prim[i] != ref.prim[i]) || (g.t[i] != ref.t[i]);
        EXPECT_EQ(diff, 0u) << "variant " << variant << " differs from the uniform grid";
    }
}

// The mailbox skips repeated tests of a triangle that lies in several cells: fewer tests
// counted (4 entries fewer than none, 8 fewer still) and, above, the same hits.
TEST(GpuVariants, MailboxSkipsRepeatedTests) {
    const Scene scene = makeProceduralScene("sphereflake:2");
    const Camera cam = Camera::defaultFor(scene.bounds(), 64, 64);
    GridBuildOptions dense;
    dense.lambda = 16;  // small cells: most triangles overlap several
    const UniformGrid grid = buildUniformGrid(scene, dense);
    Renderer r(gpu(), scene, grid);
    uint64_t tested[3] = {};
    uint32_t rays[3] = {};
    for (int i = 0; i < 3; ++i) {
        TraceOptions o;
        o.width = 64;
        o.height = 64;
        o.countStats = true;
        o.mailbox = 4u * i;
        r.setOptions(o);
        r.render(cam);
        const gpu::TraceCounters k = r.readCounters();
        tested[i] = k.trisTested;
        rays[i] = k.rays;
    }
    expectNoNewValidationErrors();
    EXPECT_EQ(rays[1], rays[0]);
    EXPECT_EQ(rays[2], rays[0]);
    EXPECT_LT(tested[1], tested[0]) << "mailbox 4 tested as many triangles as none";
    EXPECT_LT(tested[2], tested[1]) << "mailbox 8 tested as many triangles as 4";
}

// Image sizes that are not multiples of the tile size, and one pixel.
TEST(GpuVariants, OddImageSizes) {
    const Scene scene = makeProceduralScene("cornell");
    for (auto [w, h] : {std::pair{1u, 1u}, {13u, 7u}, {65u, 9u}}) {
        const Camera cam = Camera::defaultFor(scene.bounds(), w, h);
        expectAgreement(scene, cam, w, h, TraceOptions{});
    }
}

}  // namespace
}  // namespace gt::test
