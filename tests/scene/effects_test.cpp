// The effect set a scene calls for (scene/effects.h): derived from its materials, from MTL
// files (illum 3 mirror, illum 7 glass) and scene-file keys with no flag, and what --effects
// may switch off (never on).
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "scene/effects.h"
#include "scene/obj_loader.h"
#include "scene/procedural.h"
#include "scene/scene_file.h"
#include "shared/layout.h"
#include "util/error.h"

namespace gt {
namespace {

// A folder of this process and test: ctest runs the tests of this file as parallel processes,
// and two of them writing and reading the same lamp.obj / lamp.mtl raced (a reader saw the MTL
// truncated by the other's write and fell back to the default material).
std::string tempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const auto d = std::filesystem::temp_directory_path() /
                   ("gt-effects-" + std::to_string(::getpid()) + "-" + (info ? info->name() : "none"));
    std::filesystem::create_directories(d);
    // Removed when the process ends.
    static struct Folders {
        std::vector<std::filesystem::path> made;
        ~Folders() {
            std::error_code ec;
            for (const auto& f : made) std::filesystem::remove_all(f, ec);
        }
    } folders;
    if (folders.made.empty() || folders.made.back() != d) folders.made.push_back(d);
    return d.string();
}

void writeFile(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// One quad with the given MTL material body.
Scene objWithMaterial(const std::string& name, const std::string& mtlBody) {
    const std::string dir = tempDir();
    writeFile(dir + "/" + name + ".mtl", "newmtl m\n" + mtlBody);
    writeFile(dir + "/" + name + ".obj", "mtllib " + name + ".mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nusemtl m\nf 1 2 3 4\n");
    return loadObj(dir + "/" + name + ".obj");
}

TEST(Effects, DiffuseSceneCallsForShadowsOnly) {
    // Flat-faced scenes: no computed normals (scene/normals.h) and no textures.
    for (const char* name : {"cornell:point", "random:100:1"}) {
        const EffectSet e = sceneEffects(makeProceduralScene(name));
        EXPECT_TRUE(e.shadows) << name;
        EXPECT_FALSE(e.reflection || e.refraction || e.specular || e.emission || e.smoothNormals || e.textures) << name;
        EXPECT_EQ(e.maxDepth, 0u) << name;
        EXPECT_EQ(e.bits(), 0u) << name;
        EXPECT_EQ(e.names(), "shadows") << name;
    }
    // The tessellated spheres and the knot get smooth computed normals, nothing else.
    for (const char* name : {"sphereflake:1", "teapot-stadium:512"}) {
        const EffectSet e = sceneEffects(makeProceduralScene(name));
        EXPECT_TRUE(e.smoothNormals) << name;
        EXPECT_EQ(e.bits(), gpu::kFxSmoothNormals) << name;
        EXPECT_EQ(e.names(), "shadows,smooth-normals") << name;
    }
}

TEST(Effects, MirrorAndGlassMaterials) {
    Scene s = makeProceduralScene("cornell:point");
    s.materials[0].mirror = glm::vec3(0.9f);
    EffectSet e = sceneEffects(s);
    EXPECT_TRUE(e.reflection);
    EXPECT_FALSE(e.refraction);
    EXPECT_EQ(e.maxDepth, kDefaultMaxDepth);
    s.materials[1].transmission = 1.0f;
    e = sceneEffects(s);
    EXPECT_TRUE(e.reflection && e.refraction);
    EXPECT_EQ(e.names(), "shadows,reflection,refraction");
}

TEST(Effects, UnusedMaterialCallsForNothing) {
    Scene s = makeProceduralScene("cornell:point");
    Material glass;
    glass.transmission = 1.0f;
    s.materials.push_back(glass);  // no triangle uses it
    EXPECT_FALSE(sceneEffects(s).refraction);
}

TEST(Effects, MtlIllumModesNeedNoFlag) {
    const Scene mirror = objWithMaterial("mirror", "Kd 0.1 0.1 0.1\nKs 0.9 0.9 0.9\nillum 3\n");
    EXPECT_TRUE(sceneEffects(mirror).reflection);
    EXPECT_FALSE(sceneEffects(mirror).refraction);
    EXPECT_EQ(mirror.materials[0].mirror, glm::vec3(0.9f));

    const Scene glass = objWithMaterial("glass", "Kd 0 0 0\nNi 1.33\nTf 0.9 1 0.9\nillum 7\n");
    EXPECT_TRUE(sceneEffects(glass).refraction);
    EXPECT_FLOAT_EQ(glass.materials[0].ior, 1.33f);
    EXPECT_FLOAT_EQ(glass.materials[0].transmission, 1.0f);
    EXPECT_FLOAT_EQ(glass.materials[0].filter.x, 0.9f);

    const Scene lamp = objWithMaterial("lamp", "Kd 1 1 1\nKe 5 5 4\n");
    EXPECT_TRUE(sceneEffects(lamp).emission);
    const Scene shiny = objWithMaterial("shiny", "Kd 0.5 0.5 0.5\nKs 0.4 0.4 0.4\nNs 64\nillum 2\n");
    EXPECT_TRUE(sceneEffects(shiny).specular);
    EXPECT_FALSE(sceneEffects(shiny).reflection);
    const Scene plain = objWithMaterial("plain", "Kd 0.5 0.5 0.5\nillum 1\n");
    EXPECT_EQ(sceneEffects(plain).bits(), 0u);
}

TEST(Effects, SceneFileMaterialKeys) {
    const std::string dir = tempDir();
    writeFile(dir + "/quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n");
    const SceneFile f = parseSceneFile(R"({"meshes": [
        {"file": "quad.obj", "material": {"mirror": 0.8}},
        {"file": "quad.obj", "material": {"transmission": 1, "ior": 1.45, "filter": [0.9, 0.95, 1]}},
        {"file": "quad.obj", "material": {"specular": [0.5, 0.5, 0.5], "shininess": 40, "emission": 2, "emission_front_only": true}}]})",
                                       dir + "/scene.json");
    ASSERT_EQ(f.scene.materials.size(), 3u);
    EXPECT_EQ(f.scene.materials[0].mirror, glm::vec3(0.8f));
    EXPECT_FLOAT_EQ(f.scene.materials[1].ior, 1.45f);
    EXPECT_FLOAT_EQ(f.scene.materials[2].shininess, 40.0f);
    EXPECT_TRUE(f.scene.materials[2].emitsFrontOnly);
    EXPECT_FALSE(f.scene.materials[1].emitsFrontOnly);
    const EffectSet e = sceneEffects(f.scene);
    EXPECT_TRUE(e.reflection && e.refraction && e.specular && e.emission);
    try {
        parseSceneFile(R"({"meshes": [{"file": "quad.obj", "material": {"ior": 0.5}}]})", dir + "/bad.json");
        FAIL() << "ior 0.5 accepted";
    } catch (const Error& err) {
        EXPECT_NE(std::string(err.what()).find("meshes[0].material.ior"), std::string::npos) << err.what();
    }
}

// Soft shadows: an area light of the scene's own, or emissive triangles (MTL Ke, scene-file
// "emission"); a point or directional light and the light that follows the camera call for none.
TEST(Effects, AreaLightsAndEmissiveTrianglesCallForSoftShadows) {
    Scene s = makeProceduralScene("cornell:point");
    EXPECT_FALSE(sceneEffects(s).softShadows);
    EXPECT_EQ(sceneEffects(s).bits() & gpu::kFxSoftShadows, 0u);
    Light rect;
    rect.area = AreaShape::Rect;
    rect.edgeU = {1, 0, 0};
    rect.edgeV = {0, 0, 1};
    s.lights = {rect};
    EXPECT_TRUE(sceneEffects(s).softShadows);
    EXPECT_NE(sceneEffects(s).bits() & gpu::kFxSoftShadows, 0u);
    EXPECT_EQ(sceneEffects(s).names(), "shadows,soft-shadows");
    s.lightFollowsCamera = true;  // the scene's lights are not used
    EXPECT_FALSE(sceneEffects(s).softShadows);

    const Scene lamp = objWithMaterial("lamp", "Kd 0.5 0.5 0.5\nKe 4 4 4\n");
    EXPECT_TRUE(sceneEffects(lamp).emission);
    EXPECT_TRUE(sceneEffects(lamp).softShadows);
    EXPECT_FALSE(sceneEffects(lamp).multiSample);  // no scene calls for it: --spp does
    EXPECT_FALSE(restrictEffects(sceneEffects(lamp), "-soft-shadows").softShadows);
    EXPECT_TRUE(restrictEffects(sceneEffects(lamp), "-soft-shadows").emission);
    EffectSet called = sceneEffects(lamp);
    called.multiSample = true;
    EXPECT_NE(restrictEffects(called, "all").bits() & gpu::kFxMultiSample, 0u);
    EXPECT_FALSE(restrictEffects(called, "-multi-sample").multiSample);
}

// Emissive triangles are a scene's own light: an OBJ (or a scene file without lights) that has
// them is lit by them alone, without the light that follows the camera, its sky term or a
// default point light; one without them keeps the camera's light.
TEST(Effects, EmissiveTrianglesAreTheScenesOwnLight) {
    const Scene lamp = objWithMaterial("lamp", "Kd 0.5 0.5 0.5\nKe 4 4 4\n");
    EXPECT_TRUE(lamp.emitsLight());
    EXPECT_FALSE(lamp.lightFollowsCamera);
    EXPECT_TRUE(lamp.effectiveLights().empty());
    EXPECT_TRUE(lamp.frameLights(Camera{}).empty());
    EXPECT_EQ(lamp.frameSky(), 0.0);
    const Scene plain = objWithMaterial("plain", "Kd 0.5 0.5 0.5\n");
    EXPECT_FALSE(plain.emitsLight());
    EXPECT_TRUE(plain.lightFollowsCamera);
    EXPECT_EQ(plain.frameLights(Camera{}).size(), 1u);
    EXPECT_GT(plain.frameSky(), 0.0);
    // A point light of its own (--light, a scene file's "light") lights it besides the lamp.
    Scene lit = lamp;
    lit.hasLight = true;
    lit.light = {0, 5, 0};
    EXPECT_EQ(lit.effectiveLights().size(), 1u);
}

TEST(Effects, SwitchingOffNeverOn) {
    EffectSet scene;
    scene.reflection = true;
    scene.maxDepth = kDefaultMaxDepth;
    EffectSet e = restrictEffects(scene, "all");
    EXPECT_EQ(e, scene);
    e = restrictEffects(scene, "-reflection");
    EXPECT_FALSE(e.reflection);
    EXPECT_EQ(e.maxDepth, 0u);
    EXPECT_TRUE(e.shadows);
    e = restrictEffects(scene, "refraction,reflection");  // refraction is not in the scene: stays off
    EXPECT_FALSE(e.refraction);
    EXPECT_TRUE(e.reflection);
    EXPECT_FALSE(e.shadows);
    e = restrictEffects(scene, "none");
    EXPECT_FALSE(e.shadows || e.reflection);
    EXPECT_THROW(restrictEffects(scene, "mirrors"), Error);
}

}  // namespace
}  // namespace gt
