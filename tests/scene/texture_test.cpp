// Diffuse textures and computed normals on the host: an OBJ with vt and an MTL map_Kd (the PNG
// written here with stb_image_write), the bilinear wrapping sample the oracle uses, a texture
// that cannot be read (a warning naming it, the MTL file and line; the material keeps Kd),
// scene-file "texture" and "uv_scale" and their errors, and the angle-weighted normals with their
// crease (a sphere smooth, a cube flat).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "scene/effects.h"
#include "scene/normals.h"
#include "scene/obj_loader.h"
#include "scene/procedural.h"
#include "scene/scene_file.h"
#include "scene/texture.h"
#include "shared/layout.h"
#include "util/error.h"
#include "util/io.h"

namespace fs = std::filesystem;

namespace gt {
namespace {

#define EXPECT_CONTAINS(haystack, needle) \
    EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "in: " << (haystack)

// A 4 x 2 texture: row 0 (the image's top) red, green, blue, white; row 1 black, grey 128, grey
// 255-ish, yellow.
const uint32_t kTexels[8] = {0xFF0000FFu, 0xFF00FF00u, 0xFFFF0000u, 0xFFFFFFFFu,
                             0xFF000000u, 0xFF808080u, 0xFFF0F0F0u, 0xFF00FFFFu};

// A quad with texture coordinates [0, 1]^2 and a material using tex.png.
constexpr const char* kTexturedQuad =
    "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
    "usemtl tex\nf 1/1 2/2 3/3 4/4\n";

class TextureTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() / ("gt-texture-" + std::to_string(::getpid()) + "-" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_ / "img");
        writePng((dir_ / "img" / "tex.png").string(), kTexels, 4, 2);
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }
    std::string write(const std::string& name, const std::string& bytes) {
        const fs::path path = dir_ / name;
        std::ofstream(path, std::ios::binary) << bytes;
        return path.string();
    }
    // loadObj with its stderr.
    Scene load(const std::string& obj, std::string& warnings) {
        ::testing::internal::CaptureStderr();
        Scene s;
        try {
            s = loadObj(obj);
        } catch (...) {
            warnings = ::testing::internal::GetCapturedStderr();
            throw;
        }
        warnings = ::testing::internal::GetCapturedStderr();
        return s;
    }
    std::string sceneError(const std::string& json) {
        const std::string path = write("scene.json", json);
        try {
            loadSceneFile(path);
        } catch (const Error& e) {
            return e.what();
        }
        ADD_FAILURE() << "accepted: " << json;
        return "";
    }
    fs::path dir_;
};

double channel(uint32_t c, int k) { return std::pow(double((c >> (8 * k)) & 255u) / 255.0, double(gpu::kTexelGamma)); }

TEST_F(TextureTest, ObjWithVtAndMapKd) {
    write("quad.mtl", "newmtl tex\nKd 0.1 0.2 0.3\nmap_Kd img/tex.png\n");
    std::string warnings;
    const Scene s = load(write("quad.obj", kTexturedQuad), warnings);
    EXPECT_EQ(warnings, "");
    ASSERT_EQ(s.textures.size(), 1u);
    EXPECT_EQ(s.textures[0].width, 4u);
    EXPECT_EQ(s.textures[0].height, 2u);
    EXPECT_EQ(s.textures[0].path, (dir_ / "img" / "tex.png").lexically_normal().string());
    for (int i = 0; i < 8; ++i) EXPECT_EQ(s.textures[0].texels[i], kTexels[i]) << i;
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.materials[0].texture, 0);
    // Fan triangles (1, 2, 3) and (1, 3, 4): their corners' vt.
    ASSERT_EQ(s.cornerUVs.size(), 6u);
    const glm::vec2 expected[6] = {{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}};
    for (int i = 0; i < 6; ++i) EXPECT_EQ(s.cornerUVs[i], expected[i]) << i;
    const EffectSet e = sceneEffects(s);
    EXPECT_TRUE(e.textures);
    EXPECT_EQ(e.bits() & gpu::kFxTextures, gpu::kFxTextures);
    EXPECT_EQ(e.names(), "shadows,textures");
    EXPECT_FALSE(restrictEffects(e, "-textures").textures);
    EXPECT_TRUE(restrictEffects(e, "textures").textures);
}

// MTL files written on Windows separate folders with backslashes (assimp's spider.mtl:
// "map_Kd .\\wal67ar_small.jpg"): the texture is found with forward slashes.
TEST_F(TextureTest, MapKdWithBackslashesIsFound) {
    write("quad.mtl", "newmtl tex\nKd 0.1 0.2 0.3\nmap_Kd .\\img\\tex.png\n");
    std::string warnings;
    const Scene s = load(write("quad.obj", kTexturedQuad), warnings);
    EXPECT_EQ(warnings, "");
    ASSERT_EQ(s.textures.size(), 1u);
    EXPECT_EQ(s.textures[0].path, (dir_ / "img" / "tex.png").lexically_normal().string());
    EXPECT_EQ(s.materials[0].texture, 0);
}

TEST_F(TextureTest, BilinearWrappingSample) {
    Texture t;
    t.width = 4;
    t.height = 2;
    t.texels.assign(kTexels, kTexels + 8);
    // Texel centres: x = (i + 0.5) / 4, v = 1 - (j + 0.5) / 2 (row 0 at the top).
    for (uint32_t j = 0; j < 2; ++j)
        for (uint32_t i = 0; i < 4; ++i) {
            const glm::dvec2 uv((i + 0.5) / 4.0, 1.0 - (j + 0.5) / 2.0);
            const glm::dvec3 c = sampleTexture(t, uv);
            for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], channel(kTexels[j * 4 + i], k), 1e-12) << i << "," << j;
            // Repeat: a whole number of tiles away, the same sample.
            const glm::dvec3 far = sampleTexture(t, uv + glm::dvec2(3.0, -2.0));
            for (int k = 0; k < 3; ++k) EXPECT_NEAR(far[k], c[k], 1e-9);
        }
    // Half-way between texels (0, 0) and (1, 0): their mean; at u = 0 (left edge) the mean of the
    // first and the last column (wrapping).
    const glm::dvec3 mid = sampleTexture(t, {0.25, 0.75});
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(mid[k], 0.5 * (channel(kTexels[0], k) + channel(kTexels[1], k)), 1e-12);
    const glm::dvec3 edge = sampleTexture(t, {0.0, 0.75});
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(edge[k], 0.5 * (channel(kTexels[0], k) + channel(kTexels[3], k)), 1e-12);
    // At v = 1 (the top edge) the rows wrap too: the mean of rows 0 and 1 of column 0.
    const glm::dvec3 top = sampleTexture(t, {0.125, 1.0});
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(top[k], 0.5 * (channel(kTexels[0], k) + channel(kTexels[4], k)), 1e-12);
}

TEST_F(TextureTest, MissingTextureWarnsAndKeepsKd) {
    write("quad.mtl", "# a comment\nnewmtl tex\nKd 0.1 0.2 0.3\nmap_Kd img/missing.png\n");
    std::string warnings;
    const std::string obj = write("quad.obj", kTexturedQuad);
    const Scene s = load(obj, warnings);
    EXPECT_CONTAINS(warnings, "warning: " + obj);
    EXPECT_CONTAINS(warnings, (dir_ / "quad.mtl").string() + ":4: map_Kd 'img/missing.png'");
    EXPECT_CONTAINS(warnings, "missing.png: cannot read texture (no such file); using Kd");
    EXPECT_TRUE(s.textures.empty());
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_FALSE(s.materials[0].textured());
    EXPECT_EQ(s.materials[0].albedo, glm::vec3(0.1f, 0.2f, 0.3f));
    EXPECT_FALSE(sceneEffects(s).textures);

    // Not an image: the same, with stb_image's reason.
    write("img/bad.png", "this is not a PNG");
    write("quad.mtl", "newmtl tex\nKd 0.1 0.2 0.3\nmap_Kd img/bad.png\n");
    const Scene b = load(obj, warnings);
    EXPECT_CONTAINS(warnings, "quad.mtl:3: map_Kd 'img/bad.png'");
    EXPECT_CONTAINS(warnings, "bad.png: cannot read texture (");
    EXPECT_FALSE(b.materials[0].textured());

    // Without vt the texture has nothing to be sampled by.
    write("quad.mtl", "newmtl tex\nKd 0.1 0.2 0.3\nmap_Kd img/tex.png\n");
    const Scene n = load(write("novt.obj", "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nusemtl tex\nf 1 2 3\n"), warnings);
    EXPECT_CONTAINS(warnings, "quad.mtl:3: map_Kd 'img/tex.png': not every face has texture coordinates (vt); using Kd");
    EXPECT_FALSE(n.materials[0].textured());
    EXPECT_FALSE(sceneEffects(n).textures);
}

TEST_F(TextureTest, DiffuseSceneHasTexturesOff) {
    write("quad.mtl", "newmtl tex\nKd 0.5 0.5 0.5\n");
    std::string warnings;
    const Scene s = load(write("quad.obj", kTexturedQuad), warnings);
    EXPECT_EQ(s.cornerUVs.size(), 6u);  // vt kept (a scene file may texture the mesh)
    EXPECT_FALSE(sceneEffects(s).textures);
    EXPECT_EQ(sceneEffects(s).bits() & gpu::kFxTextures, 0u);
    for (const char* name : {"cornell", "sphereflake:1", "random:100:1"})
        EXPECT_FALSE(sceneEffects(makeProceduralScene(name)).textures) << name;
}

TEST_F(TextureTest, SceneFileTextureAndUvScale) {
    write("quad.mtl", "newmtl tex\nKd 0.5 0.5 0.5\n");
    write("quad.obj", kTexturedQuad);
    write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const std::string path = write("scene.json", R"({"meshes": [
        {"file": "tri.obj"},
        {"file": "quad.obj", "material": {"texture": "img/tex.png", "uv_scale": [2, 3]}},
        {"file": "quad.obj", "material": {"name": "again", "texture": "img/../img/tex.png"}}]})");
    const Scene s = loadSceneFile(path).scene;
    ASSERT_EQ(s.triangles.size(), 5u);
    ASSERT_EQ(s.textures.size(), 1u);  // read once
    ASSERT_EQ(s.cornerUVs.size(), 15u);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(s.cornerUVs[c], glm::vec2(0.0f));  // tri.obj has none
    EXPECT_EQ(s.cornerUVs[3 + 2], glm::vec2(2.0f, 3.0f));                  // (1, 1) scaled
    EXPECT_EQ(s.cornerUVs[9 + 2], glm::vec2(1.0f, 1.0f));                  // unscaled
    EXPECT_EQ(s.materials[s.materialIds[1]].texture, 0);
    EXPECT_EQ(s.materials[s.materialIds[3]].texture, 0);
    EXPECT_FALSE(s.materials[s.materialIds[0]].textured());
    EXPECT_TRUE(sceneEffects(s).textures);

    // A placed mesh keeps its MTL texture.
    write("quad.mtl", "newmtl tex\nmap_Kd img/tex.png\n");
    const Scene own = loadSceneFile(write("own.json", R"({"meshes": [{"file": "tri.obj"}, {"file": "quad.obj"}]})")).scene;
    ASSERT_EQ(own.textures.size(), 1u);
    EXPECT_EQ(own.materials[own.materialIds[1]].texture, 0);
    EXPECT_TRUE(sceneEffects(own).textures);
}

TEST_F(TextureTest, SceneFileTextureErrorsNameTheKey) {
    write("quad.obj", kTexturedQuad);
    write("quad.mtl", "newmtl tex\n");
    write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const std::string json = (dir_ / "scene.json").string();
    EXPECT_CONTAINS(sceneError(R"({"meshes": [{"file": "quad.obj", "material": {"texture": "nope.png"}}]})"),
                    json + ": meshes[0].material.texture: " + (dir_ / "nope.png").string() +
                        ": cannot read texture (no such file)");
    EXPECT_CONTAINS(sceneError(R"({"meshes": [{"file": "quad.obj", "material": {"texture": 3}}]})"),
                    ": meshes[0].material.texture: expected a string, got a number");
    EXPECT_CONTAINS(sceneError(R"({"meshes": [{"file": "quad.obj", "material": {"texture": "img"}}]})"),
                    ": meshes[0].material.texture: " + (dir_ / "img").string() + ": cannot read texture (not a file)");
    EXPECT_CONTAINS(sceneError(R"({"meshes": [{"file": "tri.obj", "material": {"texture": "img/tex.png"}}]})"),
                    ": meshes[0].material.texture: tri.obj has no texture coordinates (vt) on every face");
    EXPECT_CONTAINS(sceneError(R"({"meshes": [{"file": "quad.obj", "material": {"uv_scale": 2}}]})"),
                    ": meshes[0].material.uv_scale: \"uv_scale\" needs a \"texture\" in the same material");
    EXPECT_CONTAINS(
        sceneError(R"({"meshes": [{"file": "quad.obj", "material": {"texture": "img/tex.png", "uv_scale": [1, 2, 3]}}]})"),
        ": meshes[0].material.uv_scale: expected a number or an array of 2 numbers in [-1000000, 1000000], got an array");
    EXPECT_CONTAINS(
        sceneError(R"({"meshes": [{"file": "quad.obj", "material": {"texture": "img/tex.png", "uv_scale": [1, "a"]}}]})"),
        ": meshes[0].material.uv_scale[1]: expected a number");
    EXPECT_CONTAINS(sceneError(R"({"meshes": [{"file": "quad.obj", "material": {"textures": "img/tex.png"}}]})"),
                    ": meshes[0].material.textures: unknown key");
}

// Computed normals: smooth across a tessellated sphere (each corner's normal close to the
// radial direction), flat on a cube (90-degree creases), none for flat-faced meshes.
TEST_F(TextureTest, ComputedNormalsSmoothWithinTheCrease) {
    const Scene ico = loadObj(std::string(GT_SOURCE_DIR) + "/assets/scenes/meshes/icosphere.obj");
    ASSERT_EQ(ico.cornerNormals.size(), 3 * ico.triangles.size());
    for (size_t i = 0; i < ico.triangles.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const glm::dvec3 p = glm::normalize(glm::dvec3(ico.vertices[ico.triangles[i][c]]));
            EXPECT_GT(glm::dot(p, glm::dvec3(ico.cornerNormals[3 * i + c])), 0.999) << i;
        }
    EXPECT_TRUE(sceneEffects(ico).smoothNormals);

    const Scene cube = loadObj(std::string(GT_SOURCE_DIR) + "/assets/scenes/meshes/cube.obj");
    EXPECT_TRUE(cube.cornerNormals.empty());
    EXPECT_FALSE(sceneEffects(cube).smoothNormals);

    // Two faces at 45 degrees share an edge: smoothed at 60, creased at 30.
    Scene hinge;
    hinge.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 1}};
    hinge.triangles = {{0, 1, 2}, {1, 0, 3}};
    hinge.materialIds = {0, 0};
    hinge.materials.resize(1);
    Scene creased = hinge;
    EXPECT_TRUE(computeCornerNormals(hinge));
    EXPECT_GT(glm::dot(hinge.cornerNormals[0], glm::vec3(0, 0, 1)), 0.9f);
    EXPECT_LT(glm::dot(hinge.cornerNormals[0], glm::vec3(0, 0, 1)), 0.99f);
    EXPECT_NEAR(glm::length(hinge.cornerNormals[0]), 1.0f, 1e-6f);
    EXPECT_FALSE(computeCornerNormals(creased, 30.0));
    EXPECT_TRUE(creased.cornerNormals.empty());
    // Normals the file gives are kept.
    EXPECT_FALSE(computeCornerNormals(hinge));

    // A quad folded along its diagonal: 0.1 degrees apart the corners move 0.05 degrees, within
    // kFlatWithinDeg, so it shades flat; 1 degree apart it is smoothed.
    for (const double foldDeg : {0.1, 1.0}) {
        Scene quad;
        const float z = float(std::tan(foldDeg * 3.14159265358979323846 / 180.0) / std::sqrt(2.0));
        quad.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, z}};
        quad.triangles = {{0, 1, 2}, {0, 2, 3}};
        quad.materialIds = {0, 0};
        quad.materials.resize(1);
        EXPECT_EQ(computeCornerNormals(quad), foldDeg > kFlatWithinDeg) << foldDeg;
        EXPECT_EQ(quad.cornerNormals.empty(), foldDeg <= kFlatWithinDeg) << foldDeg;
    }
}

}  // namespace
}  // namespace gt
