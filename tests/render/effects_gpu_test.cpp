// Only what the scene calls for: the pipeline variant compiles in the scene's effect set, and the
// counters show rays of a kind only where the scene's materials send them. A diffuse scene
// renders exactly as before (tests/golden holds its images); a mirror adds reflection rays, glass
// refraction rays, and switching an effect off removes them.
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "scene/scene_file.h"
#include "util/io.h"

#include "render/gpu_fixture.h"
#include "render/gpu_scene.h"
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
    opt.width = kW;
    opt.height = kH;
    opt.countStats = true;
    GpuFrame f = renderOnGpu(scene, buildUniformGrid(scene, GridBuildOptions{}), Camera::defaultFor(scene.bounds(), kW, kH), opt);
    return {f.counters, f.effects, std::move(f.color)};
}

uint32_t materialNamed(const Scene& s, const std::string& name) {
    for (size_t i = 0; i < s.materials.size(); ++i)
        if (s.materials[i].name == name) return uint32_t(i);
    ADD_FAILURE() << "no material " << name;
    return 0;
}

TEST(EffectsGpu, DiffuseSceneCastsNoSecondaryRays) {
    const Scene s = makeProceduralScene("cornell:point");
    const Counted c = renderCounted(s);
    EXPECT_FALSE(c.effects.reflection || c.effects.refraction);
    EXPECT_EQ(c.effects.maxDepth, 0u);
    EXPECT_EQ(c.counters.raysPrimary, kW * kH);
    EXPECT_GT(c.counters.raysShadow, 0u);
    EXPECT_EQ(c.counters.raysReflection, 0u);
    EXPECT_EQ(c.counters.raysRefraction, 0u);
    EXPECT_EQ(c.counters.rays, c.counters.raysPrimary + c.counters.raysShadow);
}

// A scene without textures compiles none in and uploads one dummy texel and texture coordinate
// (in buffers of the 16-byte minimum vk::createBuffer gives every buffer).
TEST(EffectsGpu, SceneWithoutTexturesUploadsOnlyDummies) {
    const Scene s = makeProceduralScene("cornell:point");
    const Counted c = renderCounted(s);
    EXPECT_FALSE(c.effects.textures);
    const GpuScene g(gpu(), s);
    EXPECT_FALSE(g.effects().textures);
    EXPECT_EQ(g.texels().size, 16u);
    EXPECT_EQ(g.texCoords().size, 16u);

    const SceneFile f = loadSceneFile(std::string(GT_SOURCE_DIR) + "/assets/scenes/textured-spheres.json");
    const GpuScene t(gpu(), f.scene);
    EXPECT_TRUE(t.effects().textures);
    EXPECT_EQ(t.texels().size, 64u * 64u * 4u);  // textures/checker.png
    EXPECT_EQ(t.texCoords().size, 3 * f.scene.triangles.size() * 2 * sizeof(float));
    expectNoNewValidationErrors();
}

TEST(EffectsGpu, MirrorCastsReflectionRays) {
    Scene s = makeProceduralScene("cornell:point");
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
    Scene s = makeProceduralScene("cornell:point");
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

// Golden images of the effect scenes (assets/scenes), 160x120 with their own cameras, on the
// uniform grid (cornell: the box lit by an area light at its ceiling lamp, soft shadows of 16
// samples per hit at seed 0; cornell-lamp: the default box, lit by its glowing lamp; the
// hard-shadow point-light box is tests/golden/cornell.png), checked by expectMatchesGolden (a
// channel off by more than 8/255 in at most 0.1 % of the pixels; a failure writes the diff).
class EffectGolden : public ::testing::TestWithParam<const char*> {};

TEST_P(EffectGolden, MatchesReferenceImage) {
    constexpr uint32_t w = 160, h = 120;
    const std::string name = GetParam();
    const SceneFile file = loadSceneFile(std::string(GT_SOURCE_DIR) + "/assets/scenes/" + name + ".json");
    ASSERT_TRUE(file.camera);
    Camera cam = *file.camera;
    TraceOptions opt;
    opt.width = w;
    opt.height = h;
    const GpuFrame f = renderOnGpu(file.scene, buildUniformGrid(file.scene, GridBuildOptions{}), cam, opt);
    expectMatchesGolden("effects_" + name, f.color, w, h);
}

INSTANTIATE_TEST_SUITE_P(Scenes, EffectGolden, ::testing::Values("cornell-mirror-glass", "spheres", "textured-spheres", "cornell", "cornell-lamp"),
                         [](const auto& info) {
                             std::string n = info.param;
                             for (char& ch : n)
                                 if (!isalnum(ch)) ch = '_';
                             return n;
                         });

}  // namespace
}  // namespace gt::test
