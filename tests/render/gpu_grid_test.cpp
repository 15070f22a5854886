// A grid's lookup variants (render/gpu_grid.h GpuGrid::lookup) and their descriptor sets (with
// and without the inline triangle copies): each is built once and found again however often the
// options switch back and forth, so the descriptor pool, two sets per variant, never runs out.
// (NVIDIA's driver refuses a set past the pool; llvmpipe does not, so the grid counts them itself
// and these tests would see a variant built twice.)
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
    const GpuGrid::Lookup* first[2][2] = {};
    VkDescriptorSet sets[2][2][2] = {};
    for (int round = 0; round < 4; ++round)
        for (int cache = 0; cache < 2; ++cache)
            for (int radii = 0; radii < 2; ++radii) {
                const GpuGrid::Lookup& l = g.lookup(cache != 0, radii != 0, false);
                if (round == 0) first[cache][radii] = &l;
                EXPECT_EQ(&l, first[cache][radii]) << "round " << round << " cache " << cache << " radii " << radii;
                for (int inl = 0; inl < 2; ++inl) {
                    const VkDescriptorSet set = g.descriptorSet(l, inl != 0);
                    if (round == 0) sets[cache][radii][inl] = set;
                    EXPECT_EQ(set, sets[cache][radii][inl]) << "round " << round << " inline " << inl;
                }
                EXPECT_NE(sets[cache][radii][0], sets[cache][radii][1]);
            }
    expectNoNewValidationErrors();
}

TEST(GpuGridLookups, AdaptiveVariantsFoundAgain) {
    const Scene s = makeProceduralScene("sphereflake:1");
    const AdaptiveGrid grid = buildAdaptiveGrid(s, AdaptiveBuildOptions{});
    const GpuScene gs(gpu(), s);
    GpuGrid g(gpu(), gs, grid);
    const GpuGrid::Lookup* first[2][2] = {};
    VkDescriptorSet sets[2][2][2] = {};
    for (int round = 0; round < 3; ++round)
        for (int cache = 0; cache < 2; ++cache)
            for (int tree = 0; tree < 2; ++tree) {
                const GpuGrid::Lookup& l = g.lookup(cache != 0, true, tree != 0);
                if (round == 0) first[cache][tree] = &l;
                EXPECT_EQ(&l, first[cache][tree]) << "round " << round;
                for (int inl = 0; inl < 2; ++inl) {
                    const VkDescriptorSet set = g.descriptorSet(l, inl != 0);
                    if (round == 0) sets[cache][tree][inl] = set;
                    EXPECT_EQ(set, sets[cache][tree][inl]) << "round " << round << " inline " << inl;
                }
            }
    expectNoNewValidationErrors();
}

// The inline triangle copies (48 bytes a reference) are built and uploaded only when a set that
// binds them is made, and once per grid: a grid walked without them holds none.
TEST(GpuGridLookups, InlineTrianglesUploadedOnFirstUse) {
    const Scene s = makeProceduralScene("sphereflake:1");
    const AdaptiveGrid grid = buildAdaptiveGrid(s, AdaptiveBuildOptions{});
    const GpuScene gs(gpu(), s);
    GpuGrid g(gpu(), gs, grid);
    ASSERT_TRUE(g.inlineTrianglesAvailable());
    const uint64_t copies = uint64_t(grid.refs.size()) * 48;
    const uint64_t before = g.bytes();
    const GpuGrid::Lookup& l = g.lookup(false, false, false);
    (void)g.descriptorSet(l, false);
    const uint64_t without = g.bytes();
    EXPECT_LT(without - before, copies) << "a set without inline copies uploaded them";
    (void)g.descriptorSet(l, true);
    EXPECT_GE(g.bytes() - without, copies);
    const uint64_t with = g.bytes();
    (void)g.lookup(false, false, true);  // another lookup: its data, not the copies again
    (void)g.descriptorSet(g.lookup(false, false, true), true);
    EXPECT_LT(g.bytes() - with, copies) << "the inline copies were uploaded twice";
    expectNoNewValidationErrors();
}

}  // namespace
}  // namespace gt::test
