// The GPU traversal against the oracle (brute force over all triangles, double precision) on
// every procedural scene: the same triangle on >= 99.99 % of pixels, every disagreement a
// genuine near-tie, and t within a stated relative tolerance.
#include <cmath>
#include <cstdio>
#include <functional>

#include <gtest/gtest.h>

#include "accel/uniform_grid.h"
#include "reference/brute_force.h"
#include "render/gpu_fixture.h"
#include "scene/procedural.h"

namespace gt::test {
namespace {

// Tolerances (docs/testing.md): t agrees to 1e-4 relative (plus 1e-6 of the scene diagonal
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

// The yardstick kernel with its shadow ray (primary + shadow, as the benchmark's floor): the same
// hits, one shadow ray per lit hit, and shadows only ever darken: every channel at most the
// unshadowed one's (give or take one step of rounding: with the visibility no longer the
// constant 1 a driver may fuse the Lambert product differently), and some pixels darker.
TEST(BaselineKernel, ShadowRayDarkensOnly) {
    const Scene scene = makeProceduralScene("cornell:point");
    const Camera cam = Camera::defaultFor(scene.bounds(), 160, 120);
    const UniformGrid grid = buildUniformGrid(scene, {});
    TraceOptions o;
    o.baseline = true;
    o.countStats = true;
    o.dumpHits = true;
    o.shadows = false;
    const GpuFrame flat = renderOnGpu(scene, grid, cam, o);
    o.shadows = true;
    const GpuFrame lit = renderOnGpu(scene, grid, cam, o);
    EXPECT_EQ(flat.prim, lit.prim);
    EXPECT_EQ(flat.counters.rays, flat.counters.raysPrimary);
    EXPECT_GT(lit.counters.rays, lit.counters.raysPrimary);
    EXPECT_LE(lit.counters.rays, lit.counters.raysPrimary + lit.counters.hits);
    size_t darker = 0;
    for (size_t i = 0; i < flat.color.size(); ++i) {
        for (int ch = 0; ch < 3; ++ch)
            ASSERT_LE((lit.color[i] >> (8 * ch)) & 255u, ((flat.color[i] >> (8 * ch)) & 255u) + 1u) << "pixel " << i;
        darker += ((lit.color[i] >> 8) & 255u) + 8u < ((flat.color[i] >> 8) & 255u);
    }
    EXPECT_GT(darker, flat.color.size() / 50);  // the boxes' shadows
}

INSTANTIATE_TEST_SUITE_P(Procedural, GpuVsReference,
                         ::testing::Values("cornell:point", "sphereflake:2", "teapot-stadium:4096", "random:4000:3"),
                         [](const auto& info) {
                             std::string n = info.param;
                             for (char& ch : n)
                                 if (!isalnum(ch)) ch = '_';
                             return n;
                         });

// A named configuration of the variant tables below: what it changes against the first row.
struct NamedVariant {
    const char* name;
    std::function<void(TraceOptions&)> change;
    int grid = 0;  // which of the test's grids it walks (0 = the first)
};

// Renders one configuration and checks that the renderer ran the schedule asked for (no
// silent fallback) and whether it used the shared-memory cache.
GpuFrame renderVariant(Renderer& r, const Camera& cam, TraceOptions o, bool expectShared) {
    o.dumpHits = true;
    r.setOptions(o);
    r.render(cam);
    EXPECT_EQ(r.options().persistent, o.persistent) << "the schedule fell back";
    EXPECT_FALSE(r.scheduleFellBack());
    EXPECT_EQ(r.sharedCacheInUse(), expectShared);
    GpuFrame f;
    f.color = r.readColor();
    f.t = r.readHitT();
    f.prim = r.readHitPrim();
    expectNoNewValidationErrors();
    return f;
}

size_t differingPixels(const GpuFrame& a, const GpuFrame& b) {
    size_t diff = 0;
    for (size_t i = 0; i < a.prim.size(); ++i) diff += (a.prim[i] != b.prim[i]) || (a.t[i] != b.t[i]);
    return diff;
}

// Every schedule / cache / insertion / lookup-data configuration of the uniform grid gives
// exactly the same hits and image as the first row.
TEST(GpuVariants, UniformVariantsAgreeExactly) {
    // A scene with empty space around its objects, so that empty blocks are crossed in one step.
    const Scene scene = makeProceduralScene("sphereflake:2");
    const Camera cam = Camera::defaultFor(scene.bounds(), 72, 56);
    TraceOptions base;
    base.width = 72;
    base.height = 56;
    GridBuildOptions bbox;
    bbox.exactInsertion = false;
    const UniformGrid grids[2] = {buildUniformGrid(scene, {}), buildUniformGrid(scene, bbox)};
    Renderer renderers[2] = {Renderer(gpu(), scene, grids[0]), Renderer(gpu(), scene, grids[1])};
    const std::vector<NamedVariant> table = {
        {"one workgroup per tile", [](TraceOptions&) {}},
        {"persistent interleaved", [](TraceOptions& o) { o.persistent = true; }},
        {"persistent, 3x2 workgroups", [](TraceOptions& o) { o.persistent = true, o.groupsX = 3, o.groupsY = 2; }},
        {"shared-memory cache", [](TraceOptions& o) { o.sharedCache = true; }},
        {"method (persistent + shared cache)", [](TraceOptions& o) { o.persistent = true, o.sharedCache = true; }},
        {"empty radii", [](TraceOptions& o) { o.emptyRadii = true; }},
        {"empty radii, persistent", [](TraceOptions& o) { o.emptyRadii = true, o.persistent = true; }},
        {"no inline triangles", [](TraceOptions& o) { o.inlineTriangles = false; }},
        {"bounding-box insertion", [](TraceOptions&) {}, 1},
        {"bounding-box insertion, shared cache", [](TraceOptions& o) { o.sharedCache = true; }, 1},
        {"texel loads", [](TraceOptions& o) { o.texelLoads = true; }},
        {"texel loads, no inline triangles", [](TraceOptions& o) { o.texelLoads = true, o.inlineTriangles = false; }},
        {"texel loads, shared cache, persistent",
         [](TraceOptions& o) { o.texelLoads = true, o.sharedCache = true, o.persistent = true; }},
        {"texel loads, empty radii", [](TraceOptions& o) { o.texelLoads = true, o.emptyRadii = true; }},
        {"texel loads, bounding-box insertion", [](TraceOptions& o) { o.texelLoads = true; }, 1},
    };
    GpuFrame ref;
    for (size_t row = 0; row < table.size(); ++row) {
        SCOPED_TRACE(table[row].name);
        TraceOptions o = base;
        table[row].change(o);
        const GpuFrame g = renderVariant(renderers[table[row].grid], cam, o, o.sharedCache);
        EXPECT_TRUE(renderers[table[row].grid].emptySkippingInUse());
        EXPECT_EQ(renderers[table[row].grid].texelLoadsInUse(), o.texelLoads);
        EXPECT_FALSE(renderers[table[row].grid].texelLoadsFellBack());
        if (o.emptyRadii && !o.sharedCache) {
            EXPECT_TRUE(renderers[table[row].grid].emptyRadiiInUse());
        }
        if (row == 0) {
            ref = g;
            continue;
        }
        EXPECT_EQ(differingPixels(g, ref), 0u);
        EXPECT_EQ(g.color, ref.color);
    }
    // Trace-only (camera rays, no shading): the same hits, the image grey where a ray hit.
    for (bool persistent : {false, true}) {
        SCOPED_TRACE(persistent ? "trace-only, persistent" : "trace-only");
        TraceOptions o = base;
        o.traceOnly = true;
        o.persistent = persistent;
        const GpuFrame g = renderVariant(renderers[0], cam, o, false);
        EXPECT_EQ(differingPixels(g, ref), 0u);
        EXPECT_FALSE(renderers[0].options().shadows);
        EXPECT_NE(g.color, ref.color) << "the trace-only image should not be shaded";
    }
}

// The adaptive grid's configurations: map and tree lookups, the start-node cache, both
// schedules, refinement below K and voxel expansion: identical hits, equal to the uniform grid's.
// (Where a lattice is too fine for a map, the map rows walk with the tree lookup.)
void expectAdaptiveVariantsAgree(const Scene& scene, const Camera& cam, bool expectMap) {
    TraceOptions base;
    base.width = 64;
    base.height = 48;
    AdaptiveBuildOptions refined;
    refined.refineStepCost = 0.5;
    AdaptiveBuildOptions plain;
    plain.expandLayers = 0;  // voxels walked by their own boxes
    AdaptiveBuildOptions merged;
    merged.mergeStepCost = kMergeStepCost;  // several tree leaves to one voxel
    const AdaptiveGrid grids[4] = {buildAdaptiveGrid(scene, {}), buildAdaptiveGrid(scene, refined),
                                   buildAdaptiveGrid(scene, plain), buildAdaptiveGrid(scene, merged)};
    EXPECT_EQ(grids[0].hasMap(), expectMap);
    EXPECT_GT(grids[0].stats.expandedVoxels, 0.0) << "the default build should expand voxels";
    EXPECT_GT(grids[1].stats.voxels, grids[0].stats.voxels) << "refinement below K should split some voxels";
    EXPECT_GT(grids[3].stats.mergedVoxels, 0u) << "merging should merge some voxels";
    Renderer renderers[4] = {Renderer(gpu(), scene, grids[0]), Renderer(gpu(), scene, grids[1]),
                             Renderer(gpu(), scene, grids[2]), Renderer(gpu(), scene, grids[3])};
    const GpuFrame ref = renderOnGpu(scene, buildUniformGrid(scene, {}), cam, base);
    size_t hits = 0;
    for (uint32_t p : ref.prim) hits += p != 0xFFFFFFFFu;
    EXPECT_GT(hits, ref.prim.size() / 20) << "camera should see the scene";
    const std::vector<NamedVariant> table = {
        {"map lookup, inline triangles", [](TraceOptions& o) { o.inlineTriangles = true; }},
        {"map lookup, inline triangles, persistent", [](TraceOptions& o) { o.inlineTriangles = true, o.persistent = true; }},
        {"map lookup, no inline triangles", [](TraceOptions& o) { o.inlineTriangles = false; }},
        {"map lookup, no inline triangles, persistent", [](TraceOptions& o) { o.inlineTriangles = false, o.persistent = true; }},
        {"trace-only, map", [](TraceOptions& o) { o.traceOnly = true; }},
        {"trace-only, map, no inline triangles", [](TraceOptions& o) { o.inlineTriangles = false, o.traceOnly = true; }},
        {"trace-only, tree lookup", [](TraceOptions& o) { o.treeLookup = true, o.traceOnly = true; }},
        {"map lookup, shared cache asked for (nothing to cache)", [](TraceOptions& o) { o.sharedCache = true; }},
        {"tree lookup", [](TraceOptions& o) { o.treeLookup = true; }},
        {"tree lookup, cached start nodes", [](TraceOptions& o) { o.treeLookup = true, o.sharedCache = true; }},
        {"method (persistent, cached start nodes)",
         [](TraceOptions& o) { o.treeLookup = true, o.sharedCache = true, o.persistent = true; }},
        {"refined below K, map", [](TraceOptions&) {}, 1},
        {"refined below K, map, no inline triangles", [](TraceOptions& o) { o.inlineTriangles = false; }, 1},
        {"refined below K, tree, persistent", [](TraceOptions& o) { o.treeLookup = true, o.persistent = true; }, 1},
        {"unexpanded, map", [](TraceOptions&) {}, 2},
        {"unexpanded, map, no inline triangles", [](TraceOptions& o) { o.inlineTriangles = false; }, 2},
        {"unexpanded, tree, cached start nodes", [](TraceOptions& o) { o.treeLookup = true, o.sharedCache = true; }, 2},
        {"texel loads, map, inline triangles", [](TraceOptions& o) { o.texelLoads = true; }},
        {"texel loads, map, no inline triangles", [](TraceOptions& o) { o.texelLoads = true, o.inlineTriangles = false; }},
        {"texel loads, trace-only", [](TraceOptions& o) { o.texelLoads = true, o.traceOnly = true; }},
        {"texel loads, tree lookup", [](TraceOptions& o) { o.texelLoads = true, o.treeLookup = true; }},
        {"texel loads, tree, cached start nodes, persistent",
         [](TraceOptions& o) { o.texelLoads = true, o.treeLookup = true, o.sharedCache = true, o.persistent = true; }},
        {"texel loads, refined below K", [](TraceOptions& o) { o.texelLoads = true; }, 1},
        {"texel loads, unexpanded, no inline triangles", [](TraceOptions& o) { o.texelLoads = true, o.inlineTriangles = false; }, 2},
        {"merged, map", [](TraceOptions&) {}, 3},
        {"merged, map, no inline triangles", [](TraceOptions& o) { o.inlineTriangles = false; }, 3},
        {"merged, tree, cached start nodes, persistent",
         [](TraceOptions& o) { o.treeLookup = true, o.sharedCache = true, o.persistent = true; }, 3},
        {"merged, texel loads, tree lookup", [](TraceOptions& o) { o.texelLoads = true, o.treeLookup = true; }, 3},
    };
    for (const NamedVariant& v : table) {
        SCOPED_TRACE(v.name);
        TraceOptions o = base;
        v.change(o);
        const bool tree = o.treeLookup || !grids[v.grid].hasMap();
        const GpuFrame g = renderVariant(renderers[v.grid], cam, o, o.sharedCache && tree);
        EXPECT_EQ(differingPixels(g, ref), 0u) << "differs from the uniform grid";
        EXPECT_EQ(renderers[v.grid].inlineTrianglesInUse(), o.inlineTriangles && !o.baseline);
        EXPECT_EQ(renderers[v.grid].texelLoadsInUse(), o.texelLoads);
    }
}

TEST(GpuVariants, AdaptiveVariantsAgreeExactly) {
    SCOPED_TRACE("sphereflake");
    const Scene flake = makeProceduralScene("sphereflake:2");
    expectAdaptiveVariantsAgree(flake, Camera::defaultFor(flake.bounds(), 64, 48), true);
    SCOPED_TRACE("teapot in a stadium");
    const Scene stadium = makeProceduralScene("teapot-stadium:4096");
    Camera cam;
    cam.eye = {0.0, 1.5, 4.0};
    cam.target = {0.0, 0.8, 0.0};
    expectAdaptiveVariantsAgree(stadium, cam, false);
}

// The interleaved deal: with persistent workgroups Wx x Wy, tile (tx, ty) is shaded by
// workgroup (tx mod Wx, ty mod Wy); with one workgroup per tile, by workgroup (tx, ty). A deal
// of contiguous blocks of tiles fails this.
TEST(GpuVariants, InterleavedTileDeal) {
    const Scene scene = makeProceduralScene("cornell:point");
    const uint32_t w = 75, h = 61;  // 10 x 8 tiles, the last row and column partial
    const Camera cam = Camera::defaultFor(scene.bounds(), w, h);
    const UniformGrid grid = buildUniformGrid(scene, {});
    Renderer r(gpu(), scene, grid);
    const uint32_t tilesX = 10, tilesY = 8;
    for (auto [gx, gy] : {std::pair{3u, 2u}, {4u, 3u}, {1u, 1u}, {10u, 8u}, {0u, 0u}}) {
        for (bool persistent : {true, false}) {
            TraceOptions o;
            o.width = w;
            o.height = h;
            o.persistent = persistent;
            o.groupsX = gx;
            o.groupsY = gy;
            o.tileOwners = true;
            r.setOptions(o);
            r.render(cam);
            ASSERT_EQ(r.options().persistent, persistent);
            const uint32_t wx = r.groupsX(), wy = r.groupsY();
            if (persistent && gx) {
                EXPECT_EQ(wx, gx);
                EXPECT_EQ(wy, gy);
            }
            const std::vector<glm::uvec2> owners = r.readTileOwners();
            ASSERT_EQ(owners.size(), size_t(tilesX) * tilesY);
            size_t wrong = 0;
            for (uint32_t ty = 0; ty < tilesY; ++ty)
                for (uint32_t tx = 0; tx < tilesX; ++tx) {
                    const glm::uvec2 expect = persistent ? glm::uvec2(tx % wx, ty % wy) : glm::uvec2(tx, ty);
                    wrong += owners[ty * tilesX + tx] != expect;
                }
            EXPECT_EQ(wrong, 0u) << (persistent ? "persistent " : "per tile ") << wx << "x" << wy << " workgroups";
        }
    }
    expectNoNewValidationErrors();
}

// Image sizes that are not multiples of the tile size, and one pixel.
TEST(GpuVariants, OddImageSizes) {
    const Scene scene = makeProceduralScene("cornell:point");
    for (auto [w, h] : {std::pair{1u, 1u}, {13u, 7u}, {65u, 9u}}) {
        const Camera cam = Camera::defaultFor(scene.bounds(), w, h);
        expectAgreement(scene, cam, w, h, TraceOptions{});
    }
}

}  // namespace
}  // namespace gt::test
