// Bricked voxel map: on every sub-voxel of the lattice it gives the voxel the flat map gives,
// for procedural scenes and the shared meshes (as the app builds them), lattices whose edges are
// not multiples of the block edge included; both brick kinds and uniform blocks occur.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "accel/adaptive_grid.h"
#include "accel/bricked_map.h"
#include "scene/obj_loader.h"
#include "scene/procedural.h"
#include "shared/layout.h"

namespace gt {
namespace {

// Checks every sub-voxel; returns the map for further checks.
BrickedMap expectEqualEverywhere(const AdaptiveGrid& g, const std::string& what) {
    EXPECT_TRUE(g.hasMap()) << what;
    const BrickedMap m = buildBrickedMap(g);
    EXPECT_EQ(m.table.size(), size_t(m.blocks.x) * m.blocks.y * m.blocks.z) << what;
    EXPECT_EQ(m.uniformBlocks + m.narrowBricks + m.wideBricks, m.table.size()) << what;
    uint64_t wrong = 0;
    for (uint32_t z = 0; z < g.lattice.z; ++z)
        for (uint32_t y = 0; y < g.lattice.y; ++y)
            for (uint32_t x = 0; x < g.lattice.x; ++x)
                wrong += m.lookup({x, y, z}) != g.lookupMap({x, y, z});
    EXPECT_EQ(wrong, 0u) << what << ": sub-voxels whose bricked voxel differs from the flat map's";
    if (g.voxelMap.size() >= (64u << 10))  // tiny maps may grow by their table
        EXPECT_LT(m.bytes(), g.voxelMap.size() * 4) << what << ": the bricked map is not smaller";
    return m;
}

AdaptiveBuildOptions appOptions() {
    AdaptiveBuildOptions o;  // as engine/render/device_policy.cpp builds it
    o.maxPerVoxel = 6;
    o.refineStepCost = 0.5;
    o.expandLayers = 16;
    o.maxMapSubVoxels = uint64_t(1) << 23;
    return o;
}

TEST(BrickedMap, EqualsFlatMapOnProceduralScenes) {
    for (const char* name : {"cornell", "sphereflake:2", "teapot-stadium:4096", "random:20000"}) {
        const Scene s = makeProceduralScene(name);
        const AdaptiveGrid app = buildAdaptiveGrid(s, appOptions());
        if (app.hasMap()) expectEqualEverywhere(app, name);
        const AdaptiveGrid lib = buildAdaptiveGrid(s, AdaptiveBuildOptions{});  // the library defaults: other lattices
        if (lib.hasMap()) expectEqualEverywhere(lib, std::string(name) + " (library defaults)");
    }
}

TEST(BrickedMap, EqualsFlatMapOnSharedMeshes) {
    bool narrow = false, wide = false;
    for (const char* file : {"sponza_dabrovic.obj", "bunny.obj", "teapot.obj", "cornell_box.obj"}) {
        const std::string path = std::string(GT_SHARED_ASSETS) + "/" + file;
        if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found";
        const AdaptiveGrid g = buildAdaptiveGrid(loadObj(path), appOptions());
        const BrickedMap m = expectEqualEverywhere(g, file);
        narrow = narrow || m.narrowBricks > 0;
        wide = wide || m.wideBricks > 0;
        EXPECT_GT(m.uniformBlocks, 0u) << file;
    }
    EXPECT_TRUE(narrow) << "no narrow brick was exercised";
}

// Lattices of every edge modulo the block edge: the partial blocks at the far faces decode.
TEST(BrickedMap, PartialBlocksAtTheLatticeEnd) {
    const Scene s = makeProceduralScene("random:3000");
    for (uint32_t k : {3u, 5u, 9u, 17u}) {
        AdaptiveBuildOptions o;
        o.maxPerVoxel = k;
        const AdaptiveGrid g = buildAdaptiveGrid(s, o);
        expectEqualEverywhere(g, "random:3000, K=" + std::to_string(k));
    }
}

// A hand-made wide brick: indices more than 2^16 apart in one block decode as 32-bit entries.
TEST(BrickedMap, WideBrickDecodes) {
    AdaptiveGrid g;
    g.lattice = {5, 4, 4};
    g.voxelMap.assign(5 * 4 * 4, 7u);
    g.voxels.resize(200000);
    g.voxelMap[g.latticeIndex({1, 2, 3})] = 150000u;
    for (uint32_t z = 0; z < 4; ++z)
        for (uint32_t y = 0; y < 4; ++y) g.voxelMap[g.latticeIndex({4, y, z})] = 3u;  // the partial second block: uniform
    const BrickedMap m = expectEqualEverywhere(g, "hand-made");
    EXPECT_EQ(m.wideBricks, 1u);
    EXPECT_EQ(m.uniformBlocks, 1u);
}

}  // namespace
}  // namespace gt
