// Large scenes: the references, triangles and cell starts bound in chunks (kBindingRefChunks,
// kBindingTriChunks, kBindingCellChunks) render bit-identical to the same arrays bound whole,
// and the fit check's predictions and messages. The chunked paths are reached on small scenes by
// lowering the device's maxStorageBufferRange for one context (GT_DEVICE_LIMITS, vk/context.h),
// so no large scene is needed.
#include <cstdlib>

#include <gtest/gtest.h>

#include "accel/adaptive_grid.h"
#include "accel/uniform_grid.h"
#include "render/fit_check.h"
#include "render/gpu_fixture.h"
#include "render/gpu_grid.h"
#include "render/renderer.h"
#include "render/trace_layout.h"
#include "scene/camera.h"
#include "scene/procedural.h"
#include "util/error.h"

namespace gt {
namespace {

constexpr uint32_t kW = 64, kH = 48;

// A context whose descriptors reach at most `rangeBytes` (the variable is set only while the
// context is made: it reads it once).
std::unique_ptr<vk::Context> contextWithRange(uint64_t rangeBytes) {
    const std::string spec = "storage_range=" + std::to_string(rangeBytes);
    setenv("GT_DEVICE_LIMITS", spec.c_str(), 1);
    vk::ContextOptions o;
    o.validation = true;
    o.quiet = true;
    auto ctx = std::make_unique<vk::Context>(o);
    unsetenv("GT_DEVICE_LIMITS");
    return ctx;
}

struct Frame {
    std::vector<uint32_t> color, prim;
    std::vector<float> t;
    uint32_t shift = 0;
};

template <typename Grid>
Frame renderFrame(vk::Context& ctx, const Scene& scene, const Grid& grid, const Camera& cam, bool inlineTris) {
    Renderer r(ctx, scene, grid);
    TraceOptions o;
    o.width = kW;
    o.height = kH;
    o.dumpHits = true;
    o.inlineTriangles = inlineTris;
    r.setOptions(o);
    r.render(cam);
    return {r.readColor(), r.readHitPrim(), r.readHitT(), r.grid().refChunkShift()};
}

// The smallest power-of-two range that holds every other buffer but splits the references
// into at least three chunks (and at most the 8 the shaders bind).
uint64_t splittingRange(uint64_t refBytes, uint64_t otherBytes) {
    uint64_t range = 4096;
    while (range < otherBytes || range * (1 + gpu::kRefChunkSlots) < refBytes) range *= 2;
    return range;
}

template <typename Grid>
void expectChunkedMatchesWhole(const Scene& scene, const Grid& grid, uint64_t cellBytes) {
    const uint64_t refBytes = grid.refs.size() * 4ull;
    const uint64_t range = splittingRange(refBytes, std::max<uint64_t>(scene.triangleCount() * 48, cellBytes));
    ASSERT_GE(refBytes, 3 * range) << "the scene must make the references span several chunks";
    const Camera cam = Camera::defaultFor(scene.bounds(), kW, kH);
    for (bool inlineTris : {false, true}) {
        const Frame whole = renderFrame(test::gpu(), scene, grid, cam, inlineTris);
        std::unique_ptr<vk::Context> small = contextWithRange(range);
        const Frame chunked = renderFrame(*small, scene, grid, cam, inlineTris);
        EXPECT_EQ(whole.shift, 0u);
        EXPECT_NE(chunked.shift, 0u) << "range " << range << " for " << refBytes << " bytes of references";
        EXPECT_EQ(chunked.color, whole.color) << "inline " << inlineTris;
        EXPECT_EQ(chunked.prim, whole.prim) << "inline " << inlineTris;
        EXPECT_EQ(chunked.t, whole.t) << "inline " << inlineTris;
        EXPECT_EQ(small->validationErrors(), 0u);
        uint64_t hits = 0;
        for (uint32_t p : whole.prim) hits += p != 0xFFFFFFFFu;
        EXPECT_GT(hits, uint64_t(kW) * kH / 4) << "the frame must hit the scene";
    }
    test::expectNoNewValidationErrors();
}

// 2·layers triangles in stacked unit squares, tilted a little so the camera (from +z) sees the
// stack's edges too: each triangle crosses a whole layer of cells, so the references outweigh
// every other buffer.
Scene layeredScene(int layers) {
    Scene s;
    s.name = "layers";
    s.materials.push_back(Material{});
    for (int i = 0; i < layers; ++i) {
        const float z = float(i) / float(layers);
        const glm::vec3 a(0, 0, z), b(1, 0, z + 0.2f), c(1, 1, z + 0.2f), d(0, 1, z);
        s.addTriangle(a, b, c, 0);
        s.addTriangle(a, c, d, 0);
    }
    return s;
}

TEST(LargeScene, ChunkedReferencesMatchWholeUniform) {
    const Scene scene = layeredScene(500);
    GridBuildOptions o;
    o.lambda = 16;
    const UniformGrid grid = buildUniformGrid(scene, o);
    expectChunkedMatchesWhole(scene, grid, grid.cellStart.size() * 4ull);
}

TEST(LargeScene, ChunkedReferencesMatchWholeAdaptive) {
    const Scene scene = layeredScene(500);
    AdaptiveBuildOptions o;
    o.maxPerVoxel = 64;            // long voxel lists,
    o.maxMapSubVoxels = 1u << 14;  // a small map: the references dominate
    const AdaptiveGrid grid = buildAdaptiveGrid(scene, o);
    const uint64_t other = std::max<uint64_t>({(grid.voxels.size() + 1) * 16ull, grid.tree.size() * 8ull,
                                               grid.voxelMap.size() * 4ull});
    expectChunkedMatchesWhole(scene, grid, other);
}

// A uniform grid's frames through the real kernel (shadows on, inline copies off and on) and the
// baseline kernel, on the shared context and on `small`, must be identical; `shift` reads the
// chunk shift under test from the renderer, which must be 0 whole and not 0 on `small`.
// Returns that shift.
uint32_t expectKernelsMatchWhole(vk::Context& small, const Scene& scene, const UniformGrid& grid,
                                 uint32_t (*shift)(const Renderer&)) {
    const Camera cam = Camera::defaultFor(scene.bounds(), kW, kH);
    uint32_t chunkedShift = 0;
    for (int kernel = 0; kernel < 3; ++kernel) {
        auto frame = [&](vk::Context& ctx, uint32_t& s) {
            Renderer r(ctx, scene, grid);
            TraceOptions t;
            t.width = kW;
            t.height = kH;
            t.dumpHits = true;
            t.inlineTriangles = kernel == 1;
            t.baseline = kernel == 2;
            r.setOptions(t);
            r.render(cam);
            s = shift(r);
            return Frame{r.readColor(), r.readHitPrim(), r.readHitT(), 0};
        };
        uint32_t wholeShift = 0;
        const Frame whole = frame(test::gpu(), wholeShift), chunked = frame(small, chunkedShift);
        EXPECT_EQ(wholeShift, 0u);
        EXPECT_NE(chunkedShift, 0u) << "kernel " << kernel;
        EXPECT_EQ(chunked.color, whole.color) << "kernel " << kernel;
        EXPECT_EQ(chunked.prim, whole.prim) << "kernel " << kernel;
        EXPECT_EQ(chunked.t, whole.t) << "kernel " << kernel;
        uint64_t hits = 0;
        for (uint32_t p : whole.prim) hits += p != 0xFFFFFFFFu;
        EXPECT_GT(hits, uint64_t(kW) * kH / 8) << "the frame must hit the scene";
    }
    EXPECT_EQ(small.validationErrors(), 0u);
    return chunkedShift;
}

// The triangles bound in chunks (kBindingTriChunks) where they pass one descriptor's range: the
// same image, hits and distances as bound whole through every kernel.
TEST(LargeScene, ChunkedTrianglesMatchWhole) {
    const Scene scene = makeProceduralScene("random:3000:5");
    GridBuildOptions o;
    o.lambda = 1;  // few cells: the triangles outweigh every other buffer
    const UniformGrid grid = buildUniformGrid(scene, o);
    const uint64_t triBytes = scene.triangleCount() * 48ull;
    uint64_t range = 4096;
    while (range < grid.cellStart.size() * 4ull || range * (1 + gpu::kTriChunkSlots) < triBytes) range *= 2;
    ASSERT_GE(triBytes, 2 * range) << "the triangles must span at least three chunks";
    std::unique_ptr<vk::Context> small = contextWithRange(range);
    expectKernelsMatchWhole(*small, scene, grid, [](const Renderer& r) { return r.scene().triChunkShift(); });
    // Past 1 + kTriChunkSlots chunks: refused before anything is uploaded, naming the buffer.
    std::unique_ptr<vk::Context> tiny = contextWithRange(range / 4);
    try {
        checkBuffersFit(*tiny, scene.name, gridBuffers(scene, grid), "");
        FAIL() << "expected a refusal";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("the triangles buffer needs"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("4 chunks of maxStorageBufferRange"), std::string::npos) << e.what();
    }
    test::expectNoNewValidationErrors();
}

// The uniform grid's cell starts bound in chunks (kBindingCellChunks) where they pass one
// descriptor's range: the same image, hits and distances as bound whole through every kernel;
// past 1 + kCellChunkSlots chunks, refused before the build with a lambda that fits.
TEST(LargeScene, ChunkedCellsMatchWhole) {
    const Scene scene = makeProceduralScene("random:2000:3");
    GridBuildOptions o;
    o.lambda = 384;  // many cells for few triangles: the cell starts outweigh every other buffer
    const UniformGrid grid = buildUniformGrid(scene, o);
    const uint64_t cellBytes = grid.cellStart.size() * 4ull;
    uint64_t range = 4096;
    while (range < std::max<uint64_t>(scene.triangleCount() * 48ull, uint64_t(kW) * kH * 16) ||
           range * (1 + gpu::kCellChunkSlots) < cellBytes)
        range *= 2;
    ASSERT_GT(cellBytes, 2 * range) << "the cell starts must span three chunks";
    std::unique_ptr<vk::Context> small = contextWithRange(range);
    const uint32_t shift =
        expectKernelsMatchWhole(*small, scene, grid, [](const Renderer& r) { return r.grid().cellChunkShift(); });
    EXPECT_EQ(chunkCount(grid.cellStart.size(), shift), 1u + gpu::kCellChunkSlots);
    // Past 1 + kCellChunkSlots chunks: refused before the build, naming the buffer and a lambda.
    std::unique_ptr<vk::Context> tiny = contextWithRange(range / 2);
    try {
        checkSceneFits(*tiny, scene, GridKind::Uniform, o, {});
        FAIL() << "expected a refusal";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("the grid cells buffer needs"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("3 chunks of maxStorageBufferRange"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("--lambda"), std::string::npos) << e.what();
    }
    test::expectNoNewValidationErrors();
}

TEST(LargeScene, ChunkShiftSplitsOnlyPastTheRange) {
    EXPECT_EQ(refChunkShift(1000, 4000, 16), 0u);
    EXPECT_EQ(refChunkShift(1025, 4096, 16), 10u);  // 1024 references (4096 bytes) a chunk
    EXPECT_EQ(refChunkShift(8 * 1024, 4096, 16), 10u);
    EXPECT_THROW(refChunkShift(8 * 1024 + 1, 4096, 16), Error);  // a ninth chunk
    EXPECT_EQ(chunkedRefCapacity(5000), 8u * 4096);
    EXPECT_EQ(chunkShift(256, 16, 3, 4096, 16, "t", ""), 0u);
    EXPECT_EQ(chunkShift(257, 16, 3, 4096, 16, "t", ""), 8u);  // 256 vec4s (4096 bytes) a chunk
    EXPECT_THROW(chunkShift(4 * 256 + 1, 16, 3, 4096, 16, "t", ""), Error);  // a fifth chunk
}

// The estimate before the build is within a factor of the exact count (random triangles are
// the hard case: wide, and oriented every way).
TEST(LargeScene, UniformEstimateNearTheBuild) {
    for (const char* name : {"random:20000", "sphereflake:2"}) {
        const Scene scene = makeProceduralScene(name);
        const GridBuildOptions o;
        const UniformGridEstimate e = estimateUniformGrid(scene, o, 2048);
        const UniformGrid g = buildUniformGrid(scene, o);
        EXPECT_EQ(e.cells, g.cellCount()) << name;
        EXPECT_NEAR(double(e.refs), double(g.refs.size()), 0.1 * double(g.refs.size())) << name;
    }
}

// A scene predicted too big: the message names the scene, the buffer, its size and the limit,
// and a lambda that fits; after a build, the exact sizes give the same kind of message.
TEST(LargeScene, FitCheckNamesBufferAndLimit) {
    const Scene scene = layeredScene(500);
    GridBuildOptions o;
    o.lambda = 16;
    const UniformGrid grid = buildUniformGrid(scene, o);
    const uint64_t refBytes = grid.refs.size() * 4ull;
    // A range that holds the cells and triangles, but whose eight chunks do not hold the references.
    uint64_t range = 4096;
    while (range < std::max<uint64_t>(grid.cellStart.size() * 4ull, scene.triangleCount() * 48)) range *= 2;
    ASSERT_GT(refBytes, chunkedRefCapacity(range));
    std::unique_ptr<vk::Context> small = contextWithRange(range);
    try {
        checkSceneFits(*small, scene, GridKind::Uniform, o, {});
        FAIL() << "expected a refusal";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("scene 'layers' does not fit"), std::string::npos) << m;
        EXPECT_NE(m.find("grid references buffer needs"), std::string::npos) << m;
        EXPECT_NE(m.find("chunks of maxStorageBufferRange"), std::string::npos) << m;
        EXPECT_NE(m.find("--lambda"), std::string::npos) << m;
    }
    EXPECT_THROW(checkBuffersFit(*small, scene.name, gridBuffers(scene, grid), ""), Error);
    EXPECT_NO_THROW(checkBuffersFit(test::gpu(), scene.name, gridBuffers(scene, grid), ""));
    EXPECT_NO_THROW(checkSceneFits(test::gpu(), scene, GridKind::Uniform, o, {}));
}

}  // namespace
}  // namespace gt
