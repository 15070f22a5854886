// A grid's lookup variants (render/gpu_grid.h GpuGrid::lookup): each is built once and found
// again however often the options switch back and forth, so the descriptor pool, one set per
// variant, never runs out. (NVIDIA's driver refuses a set past the pool; llvmpipe does not, so
// the grid counts them itself and these tests would see a variant built twice.)
#include <gtest/gtest.h>

#include "accel/adaptive_grid.h"
#include "accel/uniform_grid.h"
#include "render/gpu_fixture.h"
#include "render/gpu_grid.h"
#include "render/gpu_scene.h"
#include "scene/procedural.h"

namespace gt::test {
namespace {

// The Cornell box has no empty occupancy block, so asking for empty radii gives a variant
// without them: asked again, that same variant is returned.
TEST(GpuGridLookups, UniformVariantsFoundAgain) {
    const Scene s = makeProceduralScene("cornell:point");
    const UniformGrid grid = buildUniformGrid(s, GridBuildOptions{});
    const GpuScene gs(gpu(), s);
    GpuGrid g(gpu(), gs, grid);
    const GpuGrid::Lookup* first[2][2][2] = {};
    for (int round = 0; round < 4; ++round)
        for (int cache = 0; cache < 2; ++cache)
            for (int radii = 0; radii < 2; ++radii)
                for (int inl = 0; inl < 2; ++inl) {
                    const GpuGrid::Lookup& l = g.lookup(cache != 0, radii != 0, false, inl != 0);
                    if (round == 0) first[cache][radii][inl] = &l;
                    EXPECT_EQ(&l, first[cache][radii][inl])
                        << "round " << round << " cache " << cache << " radii " << radii << " inline " << inl;
                    EXPECT_EQ(l.inlineTriangles, inl != 0);
                }
    expectNoNewValidationErrors();
}

TEST(GpuGridLookups, AdaptiveVariantsFoundAgain) {
    const Scene s = makeProceduralScene("sphereflake:1");
    const AdaptiveGrid grid = buildAdaptiveGrid(s, AdaptiveBuildOptions{});
    const GpuScene gs(gpu(), s);
    GpuGrid g(gpu(), gs, grid);
    const GpuGrid::Lookup* first[2][2][2] = {};
    for (int round = 0; round < 3; ++round)
        for (int cache = 0; cache < 2; ++cache)
            for (int tree = 0; tree < 2; ++tree)
                for (int inl = 0; inl < 2; ++inl) {
                    const GpuGrid::Lookup& l = g.lookup(cache != 0, true, tree != 0, inl != 0);
                    if (round == 0) first[cache][tree][inl] = &l;
                    EXPECT_EQ(&l, first[cache][tree][inl]) << "round " << round;
                }
    expectNoNewValidationErrors();
}

// The inline triangle copies (48 bytes a reference) are built and uploaded only when a lookup
// reads them: a grid walked without them holds none.
TEST(GpuGridLookups, InlineTrianglesUploadedOnFirstUse) {
    const Scene s = makeProceduralScene("sphereflake:1");
    const AdaptiveGrid grid = buildAdaptiveGrid(s, AdaptiveBuildOptions{});
    const GpuScene gs(gpu(), s);
    GpuGrid g(gpu(), gs, grid);
    ASSERT_TRUE(g.inlineTrianglesAvailable());
    const uint64_t copies = uint64_t(grid.refs.size()) * 48;
    const uint64_t before = g.bytes();
    (void)g.lookup(false, false, false, false);
    const uint64_t without = g.bytes();
    EXPECT_LT(without - before, copies) << "a lookup without inline copies uploaded them";
    const GpuGrid::Lookup& l = g.lookup(false, false, false, true);
    EXPECT_TRUE(l.inlineTriangles);
    EXPECT_GE(g.bytes() - without, copies);
    expectNoNewValidationErrors();
}

}  // namespace
}  // namespace gt::test
