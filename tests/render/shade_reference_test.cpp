// The shaded GPU image against the CPU oracle (reference/shade_reference.h): for each effect
// (mirror, glass, Blinn-Phong, and plain Lambert with shadows) the same scene rendered both ways on
// small images, the colours compared per channel and the rays compared by kind; and the oracle's
// own sanity (energy, total internal reflection at the critical angle).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "reference/shade_reference.h"
#include "render/gpu_fixture.h"
#include "scene/effects.h"
#include "scene/procedural.h"
#include "scene/scene_file.h"
#include "util/io.h"

namespace gt::test {
namespace {

constexpr uint32_t kW = 64, kH = 48;

// Tolerances. The GPU works in float, the oracle in double: away from edges the colours agree within
// kChannelTol 8-bit steps. A pixel may differ by more where the two see a different
// triangle or a different side of a shadow or a critical angle (silhouettes, shadow edges,
// grazing rays): at most kPixelFrac of them. The rays by kind may differ where a decision
// (a hit near an edge, a throughput at 1/512, total internal reflection) falls the other way
// for float: at most kRayFrac of each kind's count (on these scenes they agree exactly; each
// comparison prints both as a [shade-ref] line).
constexpr int kChannelTol = 2;
constexpr double kPixelFrac = 0.01;
constexpr double kRayFrac = 0.005;

uint32_t materialNamed(const Scene& s, const std::string& name) {
    for (size_t i = 0; i < s.materials.size(); ++i)
        if (s.materials[i].name == name) return uint32_t(i);
    ADD_FAILURE() << "no material " << name;
    return 0;
}

struct Compared {
    RefShadedImage ref;
    gpu::TraceCounters counters{};
    std::vector<uint32_t> gpu;
};

Compared compare(const Scene& scene, const Camera& cam, const std::string& what, TraceOptions opt = {}) {
    opt.width = kW;
    opt.height = kH;
    opt.countStats = true;
    GpuFrame f = renderOnGpu(scene, buildUniformGrid(scene, GridBuildOptions{}), cam, opt);
    Compared c;
    c.gpu = std::move(f.color);
    c.counters = f.counters;
    RefShadeOptions ro;
    ro.effects = f.effects;
    ro.ambient = opt.ambient;
    ro.lightSamples = f.lightSamples;
    ro.spp = opt.spp;
    ro.seed = opt.seed;
    c.ref = renderShadedReference(scene, cam, kW, kH, ro);
    const std::vector<uint32_t> expected = c.ref.packed();

    if (const char* out = std::getenv("GT_TEST_OUT")) {
        std::filesystem::create_directories(out);
        std::string file = what;
        for (char& ch : file)
            if (!isalnum(static_cast<unsigned char>(ch))) ch = '_';
        writePng(std::string(out) + "/shade_" + file + "_gpu.png", c.gpu.data(), kW, kH);
        writePng(std::string(out) + "/shade_" + file + "_ref.png", expected.data(), kW, kH);
    }
    size_t bad = 0;
    int worst = 0;
    for (size_t i = 0; i < expected.size(); ++i) {
        int diff = 0;
        for (int ch = 0; ch < 3; ++ch)
            diff = std::max(diff, std::abs(int((c.gpu[i] >> (8 * ch)) & 255) - int((expected[i] >> (8 * ch)) & 255)));
        worst = std::max(worst, diff);
        if (diff > kChannelTol) ++bad;
    }
    std::printf("[shade-ref] %s: %zu pixels off by more than %d (worst %d); rays shadow %u/%llu reflection %u/%llu "
                "refraction %u/%llu (GPU/reference)\n",
                what.c_str(), bad, kChannelTol, worst, c.counters.raysShadow, (unsigned long long)c.ref.rays.shadow,
                c.counters.raysReflection, (unsigned long long)c.ref.rays.reflection, c.counters.raysRefraction,
                (unsigned long long)c.ref.rays.refraction);
    EXPECT_LE(double(bad) / expected.size(), kPixelFrac) << what << ": " << bad << " pixels off by more than "
                                                         << kChannelTol << " (worst " << worst << ")";
    auto near = [&](const char* kind, uint64_t g, uint64_t ref) {
        const double allowed = kRayFrac * double(ref);
        EXPECT_LE(std::abs(double(g) - double(ref)), allowed) << what << ": " << kind << " rays " << g
                                                              << " on the GPU, " << ref << " in the reference";
    };
    EXPECT_EQ(c.counters.raysPrimary, c.ref.rays.primary) << what;
    near("shadow", c.counters.raysShadow, c.ref.rays.shadow);
    near("reflection", c.counters.raysReflection, c.ref.rays.reflection);
    near("refraction", c.counters.raysRefraction, c.ref.rays.refraction);
    return c;
}

Camera cameraOf(const SceneFile& f) { return *f.camera; }

TEST(ShadeReference, LambertWithShadows) {
    const Scene s = makeProceduralScene("cornell:point");
    const Compared c = compare(s, Camera::defaultFor(s.bounds(), kW, kH), "cornell");
    EXPECT_GT(c.ref.rays.shadow, 0u);
    EXPECT_EQ(c.ref.rays.reflection + c.ref.rays.refraction, 0u);
}

TEST(ShadeReference, Mirror) {
    Scene s = makeProceduralScene("cornell:point");
    s.materials[materialNamed(s, "red")].mirror = glm::vec3(0.9f);
    const Compared c = compare(s, Camera::defaultFor(s.bounds(), kW, kH), "cornell, red mirror");
    EXPECT_GT(c.ref.rays.reflection, 0u);
    EXPECT_EQ(c.ref.rays.refraction, 0u);
}

TEST(ShadeReference, Glass) {
    Scene s = makeProceduralScene("cornell:point");
    Material glass = s.materials[materialNamed(s, "white")];
    glass.name = "glass";
    glass.transmission = 1.0f;
    glass.filter = glm::vec3(0.998f, 0.999f, 0.997f);
    s.materials.push_back(glass);
    for (size_t i = s.triangles.size() - 20; i < s.triangles.size(); ++i) s.materialIds[i] = uint32_t(s.materials.size() - 1);
    const Compared c = compare(s, Camera::defaultFor(s.bounds(), kW, kH), "cornell, glass blocks");
    EXPECT_GT(c.ref.rays.refraction, 0u);
    EXPECT_GT(c.ref.rays.reflection, 0u);
}

TEST(ShadeReference, BlinnPhong) {
    Scene s = makeProceduralScene("cornell:point");
    for (Material& m : s.materials) {
        m.specular = glm::vec3(0.4f);
        m.shininess = 30.0f;
    }
    const Compared c = compare(s, Camera::defaultFor(s.bounds(), kW, kH), "cornell, Blinn-Phong");
    EXPECT_EQ(c.ref.rays.reflection + c.ref.rays.refraction, 0u);
}

TEST(ShadeReference, SceneFiles) {
    for (const char* name : {"cornell-mirror-glass", "spheres"}) {
        const SceneFile f = loadSceneFile(std::string(GT_SOURCE_DIR) + "/assets/scenes/" + name + ".json");
        ASSERT_TRUE(f.camera);
        const Compared c = compare(f.scene, cameraOf(f), name);
        EXPECT_GT(c.ref.rays.reflection, 0u) << name;
        EXPECT_GT(c.ref.rays.refraction, 0u) << name;
    }
}

// Diffuse textures: the checker floor of textured-spheres, seen directly, in the metal sphere
// and through the glass one, sampled alike by the shader and the oracle (bilinear, wrapping,
// the same decoded texels) within the tolerances above; the icosphere shades by computed normals.
// Switched off, both sides shade the floor by its albedo again.
TEST(ShadeReference, Textures) {
    const SceneFile f = loadSceneFile(std::string(GT_SOURCE_DIR) + "/assets/scenes/textured-spheres.json");
    ASSERT_TRUE(f.camera);
    const EffectSet fx = sceneEffects(f.scene);
    EXPECT_TRUE(fx.textures && fx.smoothNormals && fx.reflection && fx.refraction);
    const Compared c = compare(f.scene, cameraOf(f), "textured-spheres");
    EXPECT_GT(c.ref.rays.reflection, 0u);
    EXPECT_GT(c.ref.rays.refraction, 0u);
    TraceOptions noTextures;
    noTextures.effects = gpu::kFxAll & ~gpu::kFxTextures;
    const Compared off = compare(f.scene, cameraOf(f), "textured-spheres, textures off", noTextures);
    EXPECT_NE(c.gpu, off.gpu);
    // The checker shows: across the floor's pixels, both of its greys.
    size_t dark = 0, light = 0;
    for (uint32_t px : c.gpu) {
        const int g = int((px >> 8) & 255u);
        dark += g < 70;
        light += g > 150;
    }
    EXPECT_GT(dark, c.gpu.size() / 20);
    EXPECT_GT(light, c.gpu.size() / 20);
}

// Several lights, points and directions, from the scene's "lights": every light adds its share
// and casts its own shadow ray.
TEST(ShadeReference, DirectionalAndSeveralLights) {
    SceneFile f = loadSceneFile(std::string(GT_SOURCE_DIR) + "/assets/scenes/spheres.json");
    Light sun;
    sun.directional = true;
    sun.direction = glm::normalize(glm::dvec3(-0.4, -1.0, -0.3));
    sun.intensity = 0.6;
    Light fill;
    fill.position = glm::dvec3(-4.0, 3.0, 4.0);
    fill.intensity = 0.3;
    f.scene.lights = {sun};
    const Compared one = compare(f.scene, cameraOf(f), "spheres, sun");
    f.scene.lights = {sun, fill};
    const Compared two = compare(f.scene, cameraOf(f), "spheres, sun and fill");
    EXPECT_GT(two.ref.rays.shadow, one.ref.rays.shadow);
    EXPECT_NE(one.gpu, two.gpu);
    // Without shadow rays the shader adds the lights where it shades the hit (its loop over the
    // pipeline's light count unrolled): still every light's share.
    TraceOptions noShadows;
    noShadows.shadows = false;
    const Compared oneFlat = [&] {
        f.scene.lights = {sun};
        return compare(f.scene, cameraOf(f), "spheres, sun, no shadows", noShadows);
    }();
    f.scene.lights = {sun, fill};
    const Compared twoFlat = compare(f.scene, cameraOf(f), "spheres, sun and fill, no shadows", noShadows);
    EXPECT_EQ(twoFlat.ref.rays.shadow, 0u);
    EXPECT_EQ(twoFlat.counters.raysShadow, 0u);
    EXPECT_NE(oneFlat.gpu, twoFlat.gpu);
    EXPECT_NE(twoFlat.gpu, two.gpu);
    // Without the mirror and the glass too, the camera ray is each pixel's only ray (no path loop).
    noShadows.effects = gpu::kFxAll & ~(gpu::kFxReflection | gpu::kFxRefraction);
    const Compared camOnly = compare(f.scene, cameraOf(f), "spheres, sun and fill, camera rays only", noShadows);
    EXPECT_EQ(camOnly.counters.rays, camOnly.counters.raysPrimary);
    EXPECT_EQ(camOnly.ref.rays.reflection + camOnly.ref.rays.refraction, 0u);
    // With shadows and still nothing bouncing: the camera ray and then its hit's shadow rays, one
    // per lit light, again without the path loop.
    TraceOptions hard;
    hard.effects = noShadows.effects;
    const Compared direct = compare(f.scene, cameraOf(f), "spheres, sun and fill, camera and shadow rays", hard);
    EXPECT_EQ(direct.counters.raysShadow, direct.ref.rays.shadow);
    EXPECT_GT(direct.counters.raysShadow, direct.counters.hits);  // both lights cast rays
    EXPECT_EQ(direct.counters.rays, direct.counters.raysPrimary + direct.counters.raysShadow);
}

// A scene file without a light: the view is lit from above and behind the camera with the sky
// term, the oracle agrees, and the light still casts shadows (the image with shadows differs
// from the one without, and only by being darker).
TEST(ShadeReference, SceneWithoutALightIsLitFromTheCamera) {
    const SceneFile f = parseSceneFile(R"({
        "meshes": [{"file": "meshes/cube.obj", "transform": {"scale": [6, 0.05, 6]}},
                   {"file": "meshes/cube.obj", "transform": {"translate": [0, 1.05, 0]}}],
        "camera": {"eye": [2, 5, 7], "target": [0, 0.5, 0]}
    })", std::string(GT_SOURCE_DIR) + "/assets/scenes/unlit.json");
    ASSERT_TRUE(f.scene.lightFollowsCamera);
    const Compared c = compare(f.scene, cameraOf(f), "unlit scene file");
    EXPECT_GT(c.ref.rays.shadow, 0u);
    RefShadeOptions flat;
    flat.effects = sceneEffects(f.scene);
    flat.effects.shadows = false;
    const RefShadedImage noShadows = renderShadedReference(f.scene, cameraOf(f), kW, kH, flat);
    size_t darker = 0;
    for (size_t i = 0; i < noShadows.color.size(); ++i) {
        for (int ch = 0; ch < 3; ++ch) ASSERT_LE(c.ref.color[i][ch], noShadows.color[i][ch] + 1e-12) << "pixel " << i;
        if (c.ref.color[i].x < noShadows.color[i].x - 1e-3) ++darker;
    }
    EXPECT_GT(darker, 0u);  // a shadow
}

// A closed UV sphere of radius r around the origin, one material.
Scene closedSphere(double r, int slices, int stacks, const Material& m) {
    Scene s;
    s.name = "sphere";
    s.materials = {m};
    auto at = [&](int i, int j) {
        const double th = M_PI * j / stacks, ph = 2.0 * M_PI * i / slices;
        return glm::vec3(float(r * std::sin(th) * std::cos(ph)), float(r * std::cos(th)), float(r * std::sin(th) * std::sin(ph)));
    };
    for (int j = 0; j < stacks; ++j)
        for (int i = 0; i < slices; ++i) {
            const glm::vec3 a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            if (j > 0) s.addTriangle(a, b, c, 0);
            if (j < stacks - 1) s.addTriangle(a, c, d, 0);
        }
    return s;
}

// Light inside a closed diffuse sphere, seen from inside: nothing escapes (no miss), nothing
// shadows (every shadow ray reaches the light), and no pixel is brighter than the light times
// the albedo, on the GPU and in the oracle.
TEST(ShadeReference, ClosedDiffuseSphereLitFromInsideIsNeverBrighterThanItsLight) {
    Material m;
    m.albedo = glm::vec3(0.9f, 0.7f, 0.5f);
    Scene s = closedSphere(1.0, 32, 16, m);
    s.hasLight = true;
    s.light = glm::dvec3(0.2, 0.3, -0.1);
    Camera cam;
    cam.eye = glm::dvec3(0.0, -0.2, 0.4);
    cam.target = glm::dvec3(0.0, 0.0, -1.0);
    cam.fovDeg = 70.0;
    const Compared c = compare(s, cam, "closed sphere");
    const uint32_t bound = packColorRef(glm::dvec3(m.albedo));
    for (size_t i = 0; i < c.ref.color.size(); ++i) {
        for (int ch = 0; ch < 3; ++ch) {
            ASSERT_LE(c.ref.color[i][ch], double(m.albedo[ch]) + 1e-12) << "pixel " << i;
            ASSERT_LE((c.gpu[i] >> (8 * ch)) & 255, (bound >> (8 * ch)) & 255) << "pixel " << i;
            ASSERT_GE(c.ref.color[i][ch], 0.12 * m.albedo[ch] - 1e-12) << "pixel " << i;
        }
    }
    EXPECT_EQ(c.counters.hits, kW * kH);
    EXPECT_EQ(c.ref.rays.shadow, uint64_t(kW) * kH);  // every hit faces the light from inside
}

// A glass cube of index 1.5 seen from inside: a ray meeting the top face just past the critical
// angle (asin(1/1.5)) reflects entirely (no refraction ray); just before it, it refracts too.
TEST(ShadeReference, TotalInternalReflectionAtTheCriticalAngle) {
    Material g;
    g.name = "glass";
    g.albedo = glm::vec3(0.0f);
    g.transmission = 1.0f;
    g.ior = 1.5f;
    Scene s;
    s.materials = {g};
    const glm::vec3 c[8] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                            {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
    const int faces[6][4] = {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4}, {3, 2, 6, 7}, {0, 3, 7, 4}, {1, 2, 6, 5}};
    for (const auto& f : faces) {
        s.addTriangle(c[f[0]], c[f[1]], c[f[2]], 0);
        s.addTriangle(c[f[0]], c[f[2]], c[f[3]], 0);
    }
    s.hasLight = true;
    s.light = glm::dvec3(0.0, 5.0, 0.0);
    RefShadeOptions opt;
    opt.effects = sceneEffects(s);
    opt.effects.maxDepth = 1;
    ASSERT_TRUE(opt.effects.refraction);
    const double critical = std::asin(1.0 / 1.5);
    for (const double delta : {-0.002, 0.002}) {
        const double th = critical + delta;
        RefRayCounts counts;
        shadeRayReference(s, opt, localLights(s, Camera{}), glm::dvec3(0.0), glm::dvec3(std::sin(th), std::cos(th), 0.0),
                          glm::dvec3(0.0), counts, /*inside=*/true);
        EXPECT_EQ(counts.primary, 1u);
        EXPECT_EQ(counts.reflection, 1u) << "angle " << th;
        EXPECT_EQ(counts.refraction, delta < 0.0 ? 1u : 0u) << "angle " << th;
        EXPECT_EQ(counts.shadow, 0u);  // glass has no diffuse share
    }
}


// ---- soft shadows, emissive triangles, multi-sampling ------------------------------------------
// The GPU draws the same samples as the oracle (shared/layout.h sampleRandom with the same keys,
// the same strata), so at a fixed seed the images agree within the tolerances above (kChannelTol,
// kPixelFrac: a sample point differs only by float rounding, which may move a shadow ray across
// an occluder's edge). The rays by kind must be equal: every decision that counts a ray (a hit
// facing a sample, the light's side of a rectangle, the triangle picked by its integer range)
// is made on the same numbers on both sides.

namespace softfx {

void expectSameRays(const Compared& c, const std::string& what) {
    EXPECT_EQ(uint64_t(c.counters.raysPrimary), c.ref.rays.primary) << what;
    EXPECT_EQ(uint64_t(c.counters.raysShadow), c.ref.rays.shadow) << what;
    EXPECT_EQ(uint64_t(c.counters.raysReflection), c.ref.rays.reflection) << what;
    EXPECT_EQ(uint64_t(c.counters.raysRefraction), c.ref.rays.refraction) << what;
}

SceneFile sceneFile(const char* name) {
    return loadSceneFile(std::string(GT_SOURCE_DIR) + "/assets/scenes/" + name + ".json");
}

// Shadow rays a frame casts are the light samples of every lit hit: with n samples per area
// light, n per hit that faces the light.
TEST(SoftShadows, RectLightMatchesReference) {
    const SceneFile f = sceneFile("cornell");
    TraceOptions opt;
    opt.lightSamples = 4;
    opt.seed = 7;
    const Compared c = compare(f.scene, cameraOf(f), "cornell, rect light, 4 samples", opt);
    expectSameRays(c, "rect light");
    EXPECT_GT(c.ref.rays.shadow, c.ref.rays.primary);  // several samples per lit hit
    EXPECT_EQ(c.ref.rays.reflection + c.ref.rays.refraction, 0u);
}

TEST(SoftShadows, SphereLightMatchesReference) {
    SceneFile f = sceneFile("spheres");
    Light sphere;
    sphere.area = AreaShape::Sphere;
    sphere.position = glm::dvec3(-2.0, 5.0, 3.0);
    sphere.radius = 1.0;
    f.scene.lights = {sphere};
    TraceOptions opt;
    opt.lightSamples = 9;  // 3x3 strata
    const Compared c = compare(f.scene, cameraOf(f), "spheres, sphere light, 9 samples", opt);
    expectSameRays(c, "sphere light");
    EXPECT_GT(c.ref.rays.shadow, c.ref.rays.primary);
}

TEST(SoftShadows, EmissiveTrianglesMatchReference) {
    const SceneFile f = sceneFile("cornell-emissive");
    TraceOptions opt;
    opt.lightSamples = 5;  // not a square: strips
    const Compared c = compare(f.scene, cameraOf(f), "cornell, emissive lamp, 5 samples", opt);
    expectSameRays(c, "emissive triangles");
    EXPECT_GT(c.ref.rays.shadow, c.ref.rays.primary);
}

// A scene lit by an emissive mesh alone (no light of its own, none following the camera): the
// GPU agrees with the oracle, and every shadow ray aims at the lamp.
TEST(SoftShadows, SceneLitByItsEmissiveMeshAlone) {
    const SceneFile f = parseSceneFile(R"({
        "meshes": [{"file": "meshes/cube.obj", "transform": {"scale": [6, 0.05, 6]}},
                   {"file": "meshes/cube.obj", "transform": {"translate": [0, 1.05, 0]}},
                   {"file": "meshes/cube.obj", "material": {"name": "lamp", "albedo": [0.8, 0.8, 0.8], "emission": 6},
                    "transform": {"scale": [1, 0.05, 1], "translate": [0, 3, 0]}}],
        "camera": {"eye": [2, 5, 7], "target": [0, 0.5, 0]}
    })", std::string(GT_SOURCE_DIR) + "/assets/scenes/lamp.json");
    ASSERT_FALSE(f.scene.lightFollowsCamera);
    ASSERT_TRUE(f.scene.effectiveLights().empty());
    TraceOptions opt;
    opt.lightSamples = 4;
    const Compared c = compare(f.scene, cameraOf(f), "emissive mesh alone, 4 samples", opt);
    expectSameRays(c, "emissive mesh alone");
    EXPECT_GT(c.ref.rays.shadow, c.ref.rays.primary);
}

// The procedural box's lamp emits to its front only (down): the GPU agrees with the oracle
// hit for hit; the ceiling above it, behind the emitter, casts no shadow ray at it (the same
// lamp emitting to both sides does); and where the camera sees the lamp it is at full white.
TEST(SoftShadows, FrontOnlyEmitterLightsOneSide) {
    Scene s = makeProceduralScene("cornell");
    const Camera cam = Camera::defaultFor(s.bounds(), kW, kH);
    TraceOptions opt;
    opt.lightSamples = 4;
    const Compared front = compare(s, cam, "cornell, front-only lamp, 4 samples", opt);
    expectSameRays(front, "front-only lamp");
    // Pixels whose ray meets the lamp's plane (y = 548) well inside the lamp's rectangle.
    const Camera::Basis basis = cam.basis(kW, kH);
    size_t lampPixels = 0;
    for (uint32_t y = 0; y < kH; ++y)
        for (uint32_t x = 0; x < kW; ++x) {
            const glm::dvec3 d = cam.direction(basis, x, y, kW, kH);
            if (!(d.y > 0.0)) continue;
            const glm::dvec3 q = cam.eye + (548.0 - cam.eye.y) / d.y * d;
            if (q.x < 218.0 || q.x > 338.0 || q.z < 232.0 || q.z > 327.0) continue;
            ++lampPixels;
            EXPECT_EQ(front.gpu[y * kW + x] & 0xFFFFFFu, 0xFFFFFFu) << "lamp pixel " << x << "," << y;
        }
    EXPECT_GT(lampPixels, 0u);

    for (Material& m : s.materials) m.emitsFrontOnly = false;
    const Compared both = compare(s, cam, "cornell, two-sided lamp, 4 samples", opt);
    expectSameRays(both, "two-sided lamp");
    EXPECT_GT(both.ref.rays.shadow, front.ref.rays.shadow);
}

TEST(SoftShadows, MultiSampleMatchesReference) {
    const Scene s = makeProceduralScene("cornell:point");
    TraceOptions opt;
    opt.spp = 4;
    opt.seed = 3;
    const Compared c = compare(s, Camera::defaultFor(s.bounds(), kW, kH), "cornell, 4 spp", opt);
    expectSameRays(c, "4 spp");
    EXPECT_EQ(c.ref.rays.primary, 4ull * kW * kH);
}

TEST(SoftShadows, AreaLightAndMultiSampleTogether) {
    const SceneFile f = sceneFile("cornell");
    TraceOptions opt;
    opt.lightSamples = 4;
    opt.spp = 2;
    expectSameRays(compare(f.scene, cameraOf(f), "cornell, rect light, 4 samples, 2 spp", opt), "both");
}

// Without area lights soft shadows are compiled out: exactly one shadow ray per light per lit
// hit (the oracle's count, whatever --light-samples says), the same image as the default.
TEST(SoftShadows, NoAreaLightCastsOneShadowRayPerLight) {
    const Scene s = makeProceduralScene("cornell:point");
    const Camera cam = Camera::defaultFor(s.bounds(), kW, kH);
    const Compared base = compare(s, cam, "cornell, point light");
    TraceOptions opt;
    opt.lightSamples = 16;
    const Compared asked = compare(s, cam, "cornell, point light, 16 samples asked", opt);
    EXPECT_EQ(asked.counters.raysShadow, base.counters.raysShadow);
    EXPECT_EQ(asked.gpu, base.gpu);
    EXPECT_LE(base.counters.raysShadow, base.counters.hits);  // one light, at most one ray per hit
    EXPECT_EQ(uint64_t(base.counters.raysShadow), base.ref.rays.shadow);

    const UniformGrid grid = buildUniformGrid(s, GridBuildOptions{});
    Renderer r(gpu(), s, grid);
    r.setOptions(opt);
    EXPECT_FALSE(r.effects().softShadows);
    EXPECT_EQ(r.effects().bits() & gpu::kFxSoftShadows, 0u);
    EXPECT_EQ(r.lightSamples(), 1u);
}

// Two renders with the same seed are identical; another seed draws other samples.
TEST(SoftShadows, ImagesAreReproducible) {
    const SceneFile f = sceneFile("cornell");
    const UniformGrid grid = buildUniformGrid(f.scene, GridBuildOptions{});
    auto render = [&](uint32_t seed) {
        Renderer r(gpu(), f.scene, grid);
        TraceOptions opt;
        opt.width = kW;
        opt.height = kH;
        opt.lightSamples = 4;
        opt.spp = 2;
        opt.seed = seed;
        r.setOptions(opt);
        r.render(cameraOf(f));
        return r.readColor();
    };
    const std::vector<uint32_t> a = render(1), b = render(1), c = render(2);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
    expectNoNewValidationErrors();
}

// Accumulation (the window at rest): frame 0 is the plain frame, bit for bit; after N frames
// (seeds seed .. seed + N - 1) each pixel shows the mean of those N frames in linear colour,
// which the test forms from N separate renders (8-bit, gamma 2.2 decoded): within 2/255 a
// channel. A scene that draws no samples averages to its own image.
TEST(SoftShadows, AccumulatedFramesShowTheMeanOfTheirSeeds) {
    const SceneFile f = sceneFile("cornell");
    const UniformGrid grid = buildUniformGrid(f.scene, GridBuildOptions{});
    TraceOptions opt;
    opt.width = kW;
    opt.height = kH;
    opt.lightSamples = 2;
    opt.seed = 5;
    constexpr uint32_t kFrames = 6;
    std::vector<std::vector<uint32_t>> single;
    {
        Renderer r(gpu(), f.scene, grid);
        for (uint32_t n = 0; n < kFrames; ++n) {
            TraceOptions o = opt;
            o.seed = opt.seed + n;
            r.setOptions(o);
            r.render(cameraOf(f));
            single.push_back(r.readColor());
        }
    }
    Renderer r(gpu(), f.scene, grid);
    TraceOptions acc = opt;
    acc.accumulate = true;
    r.setOptions(acc);
    r.render(cameraOf(f), 0);
    EXPECT_EQ(r.readColor(), single[0]) << "a restarted mean is the plain frame";
    for (uint32_t n = 1; n < kFrames; ++n) r.render(cameraOf(f), n);
    const std::vector<uint32_t> mean = r.readColor();
    auto decode = [](uint32_t px, int c) { return std::pow(double((px >> (8 * c)) & 255u) / 255.0, 2.2); };
    int worst = 0;
    size_t differsFromFirst = 0;
    for (size_t i = 0; i < mean.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            double sum = 0.0;
            for (const auto& img : single) sum += decode(img[i], c);
            const int expected = int(std::lround(std::pow(sum / kFrames, 1.0 / 2.2) * 255.0));
            worst = std::max(worst, std::abs(int((mean[i] >> (8 * c)) & 255u) - expected));
        }
        differsFromFirst += mean[i] != single[0][i];
    }
    EXPECT_LE(worst, 2) << "a channel differs from the mean of the separate frames by " << worst << "/255";
    EXPECT_GT(differsFromFirst, mean.size() / 20) << "the soft shadows' noise should average out";

    // Nothing sampled: the mean of identical frames is the frame.
    const Scene point = makeProceduralScene("cornell:point");
    const UniformGrid pg = buildUniformGrid(point, GridBuildOptions{});
    Renderer pr(gpu(), point, pg);
    const Camera cam = Camera::defaultFor(point.bounds(), kW, kH);
    pr.setOptions(opt);
    pr.render(cam);
    const std::vector<uint32_t> plain = pr.readColor();
    pr.setOptions(acc);
    for (uint32_t n = 0; n < 4; ++n) pr.render(cam, n);
    const std::vector<uint32_t> same = pr.readColor();
    int off = 0;
    for (size_t i = 0; i < plain.size(); ++i)
        for (int c = 0; c < 3; ++c) off = std::max(off, std::abs(int((plain[i] >> (8 * c)) & 255u) - int((same[i] >> (8 * c)) & 255u)));
    EXPECT_LE(off, 1);
    expectNoNewValidationErrors();
}

// Switching soft shadows off shines each area light from its centre: one shadow ray per lit hit.
TEST(SoftShadows, SwitchedOffAreaLightIsAPointAtItsCentre) {
    SceneFile f = sceneFile("cornell");
    TraceOptions opt;
    opt.effects = gpu::kFxAll & ~gpu::kFxSoftShadows;
    const Compared off = compare(f.scene, cameraOf(f), "cornell, rect light as a point", opt);
    f.scene.lights[0] = Light{};
    f.scene.lights[0].position = sceneFile("cornell").scene.lights[0].centre();
    const Compared point = compare(f.scene, cameraOf(f), "cornell, point at the rect's centre");
    EXPECT_EQ(off.gpu, point.gpu);
    EXPECT_EQ(off.counters.raysShadow, point.counters.raysShadow);
}

}  // namespace softfx

}  // namespace
}  // namespace gt::test
