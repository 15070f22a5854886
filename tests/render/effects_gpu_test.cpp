// Only what the scene calls for: the pipeline variant compiles in the scene's effect set, and the
// counters show rays of a kind only where the scene's materials send them. A diffuse scene
// renders exactly as before (tests/golden holds its images); a mirror adds reflection rays, glass
// refraction rays, and switching an effect off removes them.
#include <gtest/gtest.h>

#include "render/gpu_fixture.h"
#include "scene/effects.h"
#include "scene/procedural.h"

namespace gt::test {
namespace {

constexpr uint32_t kW = 64, kH = 48;

struct Counted {
    gpu::TraceCounters counters;
    EffectSet effects;
    std::vector<uint32_t> color;
};

Counted renderCounted(const Scene& scene, TraceOptions opt = {}) {
    const UniformGrid grid = buildUniformGrid(scene, GridBuildOptions{});
    Renderer r(gpu(), scene, grid);
    opt.width = kW;
    opt.height = kH;
    opt.countStats = true;
    r.setOptions(opt);
    r.render(Camera::defaultFor(scene.bounds(), kW, kH));
    Counted c{r.readCounters(), r.effects(), r.readColor()};
    expectNoNewValidationErrors();
    return c;
}

uint32_t materialNamed(const Scene& s, const std::string& name) {
    for (size_t i = 0; i < s.materials.size(); ++i)
        if (s.materials[i].name == name) return uint32_t(i);
    ADD_FAILURE() << "no material " << name;
    return 0;
}

TEST(EffectsGpu, DiffuseSceneCastsNoSecondaryRays) {
    const Scene s = makeProceduralScene("cornell");
    const Counted c = renderCounted(s);
    EXPECT_FALSE(c.effects.reflection || c.effects.refraction);
    EXPECT_EQ(c.effects.maxDepth, 0u);
    EXPECT_EQ(c.counters.raysPrimary, kW * kH);
    EXPECT_GT(c.counters.raysShadow, 0u);
    EXPECT_EQ(c.counters.raysReflection, 0u);
    EXPECT_EQ(c.counters.raysRefraction, 0u);
    EXPECT_EQ(c.counters.rays, c.counters.raysPrimary + c.counters.raysShadow);
}

TEST(EffectsGpu, MirrorCastsReflectionRays) {
    Scene s = makeProceduralScene("cornell");
    s.materials[materialNamed(s, "red")].mirror = glm::vec3(0.9f);
    const Counted c = renderCounted(s);
    EXPECT_TRUE(c.effects.reflection);
    EXPECT_FALSE(c.effects.refraction);
    EXPECT_GT(c.counters.raysReflection, 0u);
    EXPECT_EQ(c.counters.raysRefraction, 0u);
    EXPECT_EQ(c.counters.rays,
              c.counters.raysPrimary + c.counters.raysShadow + c.counters.raysReflection + c.counters.raysRefraction);

    // Switched off, the variant has no reflection and casts none; the mirror's share is then dark.
    TraceOptions off;
    off.effects = gpu::kFxAll & ~gpu::kFxReflection;
    const Counted d = renderCounted(s, off);
    EXPECT_FALSE(d.effects.reflection);
    EXPECT_EQ(d.counters.raysReflection, 0u);
    EXPECT_NE(c.color, d.color);
}

TEST(EffectsGpu, GlassCastsRefractionRays) {
    Scene s = makeProceduralScene("cornell");
    // The blocks (and walls) share "white": make the first white triangles' material glass via a
    // copy, so that the walls stay diffuse.
    const uint32_t white = materialNamed(s, "white");
    Material glass = s.materials[white];
    glass.name = "glass";
    glass.transmission = 1.0f;
    glass.ior = 1.5f;
    s.materials.push_back(glass);
    const uint32_t glassId = uint32_t(s.materials.size() - 1);
    // The blocks are the last triangles of the published data: the final 20 (two blocks).
    for (size_t i = s.triangles.size() - 20; i < s.triangles.size(); ++i) s.materialIds[i] = glassId;
    const Counted c = renderCounted(s);
    EXPECT_TRUE(c.effects.refraction && c.effects.reflection);
    EXPECT_GT(c.counters.raysRefraction, 0u);
    EXPECT_GT(c.counters.raysReflection, 0u);  // Fresnel reflection and total internal reflection

    // Depth 0: the loop casts primary and shadow rays only.
    TraceOptions flat;
    flat.maxDepth = 0;
    const Counted f = renderCounted(s, flat);
    EXPECT_EQ(f.counters.raysRefraction, 0u);
    EXPECT_EQ(f.counters.raysReflection, 0u);
}

}  // namespace
}  // namespace gt::test
