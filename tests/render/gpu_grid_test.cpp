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
    const GpuGrid::Lookup* first[2][2] = {};
    for (int round = 0; round < 4; ++round)
        for (int cache = 0; cache < 2; ++cache)
            for (int radii = 0; radii < 2; ++radii) {
                const GpuGrid::Lookup& l = g.lookup(cache != 0, radii != 0, false, false);
                if (round == 0) first[cache][radii] = &l;
                EXPECT_EQ(&l, first[cache][radii]) << "round " << round << " cache " << cache << " radii " << radii;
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
                for (int bricked = 0; bricked < 2; ++bricked) {
                    const GpuGrid::Lookup& l = g.lookup(cache != 0, true, tree != 0, bricked != 0);
                    if (round == 0) first[cache][tree][bricked] = &l;
                    EXPECT_EQ(&l, first[cache][tree][bricked]) << "round " << round;
                }
    expectNoNewValidationErrors();
}

}  // namespace
}  // namespace gt::test
