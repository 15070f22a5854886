// loadSceneFile(): the JSON scene format. Valid files (meshes placed and merged with a
// procedural scene, light, camera) and, for every kind of bad input, a gt::Error that names the
// file and the line:column (syntax) or the key path (values); plus a mutation fuzz.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "scene/procedural.h"
#include "scene/scene_file.h"
#include "util/error.h"

namespace fs = std::filesystem;

namespace gt {
namespace {

#define EXPECT_CONTAINS(haystack, needle) \
    EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "in: " << (haystack)

// One triangle (0,0,0) (1,0,0) (0,1,0) and a unit quad in the z = 0 plane.
constexpr const char* kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
constexpr const char* kQuad = "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nusemtl blue\nf 1 2 3 4\n";

// A fresh directory per test, with tri.obj, quad.obj (+ quad.mtl) in it; removed afterwards.
class SceneFileTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("gt-scenefile-" + std::to_string(::getpid()) + "-" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        write("tri.obj", kTriangle);
        write("quad.obj", kQuad);
        write("quad.mtl", "newmtl blue\nKd 0 0 1\n");
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }
    std::string write(const std::string& name, const std::string& bytes) {
        const fs::path path = dir_ / name;
        fs::create_directories(path.parent_path());
        std::ofstream(path, std::ios::binary) << bytes;
        return path.string();
    }
    // The message of the gt::Error that loading `json` (as scene.json) throws.
    std::string error(const std::string& json) {
        const std::string path = write("scene.json", json);
        try {
            loadSceneFile(path);
        } catch (const Error& e) {
            const std::string msg = e.what();
            EXPECT_EQ(msg.rfind(path, 0), 0u) << "message does not start with the file: " << msg;
            return msg.substr(std::min(msg.size(), path.size()));  // without the path
        }
        ADD_FAILURE() << "accepted: " << json;
        return "";
    }
    fs::path dir_;
};

void expectValidScene(const Scene& s) {
    ASSERT_FALSE(s.triangles.empty());
    ASSERT_EQ(s.materialIds.size(), s.triangles.size());
    ASSERT_FALSE(s.materials.empty());
    for (const glm::uvec3& t : s.triangles)
        for (int k = 0; k < 3; ++k) ASSERT_LT(t[k], s.vertices.size());
    for (uint32_t m : s.materialIds) ASSERT_LT(m, s.materials.size());
    for (const glm::vec3& v : s.vertices) ASSERT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z));
}

TEST_F(SceneFileTest, MeshesTransformsAndMaterials) {
    const SceneFile f = loadSceneFile(write("scene.json", R"({
        "meshes": [
            {"file": "tri.obj"},
            {"file": "tri.obj", "transform": {"scale": 2, "translate": [10, 0, -1]},
             "material": {"name": "clay", "albedo": [0.5, 0.25, 1]}},
            {"file": "quad.obj", "transform": {"scale": [1, 3, 1]}}
        ]
    })"));
    const Scene& s = f.scene;
    expectValidScene(s);
    EXPECT_EQ(s.name, (dir_ / "scene.json").string());
    ASSERT_EQ(s.triangles.size(), 1u + 1u + 2u);
    // Mesh 1: p * 2 + (10, 0, -1), in file order after mesh 0.
    const glm::uvec3 t1 = s.triangles[1];
    EXPECT_EQ(s.vertices[t1[0]], glm::vec3(10, 0, -1));
    EXPECT_EQ(s.vertices[t1[1]], glm::vec3(12, 0, -1));
    EXPECT_EQ(s.vertices[t1[2]], glm::vec3(10, 2, -1));
    // Mesh 2: scaled per axis.
    EXPECT_EQ(s.vertices[s.triangles[2][2]], glm::vec3(1, 3, 0));
    // Materials: tri.obj's default, the override, quad.obj's MTL material.
    ASSERT_EQ(s.materials.size(), 3u);
    EXPECT_EQ(s.materials[s.materialIds[0]].name, "default");
    EXPECT_EQ(s.materials[s.materialIds[1]].name, "clay");
    EXPECT_EQ(s.materials[s.materialIds[1]].albedo, glm::vec3(0.5f, 0.25f, 1.0f));
    EXPECT_EQ(s.materials[s.materialIds[2]].name, "blue");
    EXPECT_EQ(s.materialIds[2], s.materialIds[3]);
    EXPECT_FALSE(s.hasLight);
    EXPECT_FALSE(f.camera.has_value());
}

TEST_F(SceneFileTest, LightsArrayOfPointAndDirectionalLights) {
    const SceneFile f = loadSceneFile(write("scene.json", R"({
        "procedural": "cornell",
        "lights": [{"type": "point", "position": [1, 2, 3], "intensity": 0.5},
                   {"type": "directional", "direction": [0, -2, 0]}]
    })"));
    const Scene& s = f.scene;
    ASSERT_EQ(s.lights.size(), 2u);
    EXPECT_FALSE(s.lights[0].directional);
    EXPECT_EQ(s.lights[0].position, glm::dvec3(1, 2, 3));
    EXPECT_EQ(s.lights[0].intensity, 0.5);
    EXPECT_TRUE(s.lights[1].directional);  // the box's lamp is gone: the file's lights replace it
    EXPECT_EQ(s.lights[1].direction, glm::dvec3(0, -1, 0));  // normalized
    EXPECT_EQ(s.lights[1].intensity, 1.0);
    EXPECT_EQ(s.effectiveLights(), s.lights);
}

TEST_F(SceneFileTest, AreaLightsSphereAndRect) {
    const SceneFile f = loadSceneFile(write("scene.json", R"({
        "procedural": "cornell",
        "lights": [{"type": "sphere", "center": [1, 2, 3], "radius": 0.5, "intensity": 2},
                   {"type": "rect", "corner": [0, 5, 0], "edge1": [2, 0, 0], "edge2": [0, 0, 4]}]
    })"));
    const Scene& s = f.scene;
    ASSERT_EQ(s.lights.size(), 2u);
    EXPECT_EQ(s.lights[0].area, AreaShape::Sphere);
    EXPECT_EQ(s.lights[0].position, glm::dvec3(1, 2, 3));
    EXPECT_EQ(s.lights[0].radius, 0.5);
    EXPECT_EQ(s.lights[0].intensity, 2.0);
    EXPECT_EQ(s.lights[1].area, AreaShape::Rect);
    EXPECT_EQ(s.lights[1].edgeU, glm::dvec3(2, 0, 0));
    EXPECT_EQ(s.lights[1].edgeV, glm::dvec3(0, 0, 4));
    EXPECT_EQ(s.lights[1].centre(), glm::dvec3(1, 5, 2));
    EXPECT_FALSE(s.lights[1].directional);
}

TEST_F(SceneFileTest, AreaLightErrorsNameTheKey) {
    const std::string head = R"({"procedural": "cornell", "lights": [)";
    auto err = [&](const std::string& light) { return error(head + light + "]}"); };
    EXPECT_NE(err(R"({"type": "sphere", "center": [0, 0, 0]})").find("lights[0]: missing required key 'radius'"),
              std::string::npos);
    EXPECT_NE(err(R"({"type": "sphere", "center": [0, 0, 0], "radius": -1})").find("lights[0].radius: expected a finite number"),
              std::string::npos);
    EXPECT_NE(err(R"({"type": "sphere", "position": [0, 0, 0], "radius": 1})")
                  .find("lights[0].position: a sphere light takes \"center\", \"radius\""),
              std::string::npos);
    EXPECT_NE(err(R"({"type": "rect", "corner": [0, 0, 0], "edge1": [1, 0, 0]})").find("lights[0]: missing required key 'edge2'"),
              std::string::npos);
    EXPECT_NE(err(R"({"type": "rect", "corner": [0, 0, 0], "edge1": [1, 0, 0], "edge2": [2, 0, 0]})")
                  .find("lights[0].edge2: the edges must span a rectangle"),
              std::string::npos);
    EXPECT_NE(err(R"({"type": "rect", "corner": [0, 0], "edge1": [1, 0, 0], "edge2": [0, 1, 0]})")
                  .find("lights[0].corner: expected an array of 3 numbers"),
              std::string::npos);
    EXPECT_NE(err(R"({"type": "point", "position": [0, 0, 0], "radius": 1})")
                  .find("lights[0].radius: a point light takes \"position\""),
              std::string::npos);
    EXPECT_NE(err(R"({"type": "rect", "corner": [0, 0, 0], "edge1": [1, 0, 0], "edge2": [0, 1, 0], "size": 1})")
                  .find("lights[0].size: unknown key"),
              std::string::npos);
}

TEST_F(SceneFileTest, LightsErrorsNameTheKey) {
    const std::string head = R"({"procedural": "cornell", )";
    EXPECT_NE(error(head + R"("lights": 3})").find("lights: expected an array of lights"), std::string::npos);
    EXPECT_NE(error(head + R"("lights": []})").find("lights: expected at least one light"), std::string::npos);
    EXPECT_NE(error(head + R"("lights": [{"type": "spot", "position": [0, 0, 0]}]})").find("lights[0].type: unknown light type 'spot'"),
              std::string::npos);
    EXPECT_NE(error(head + R"("lights": [{"type": "point"}]})").find("lights[0]: missing required key 'position'"),
              std::string::npos);
    EXPECT_NE(error(head + R"("lights": [{"type": "directional", "direction": [0, 0, 0]}]})")
                  .find("lights[0].direction: must not be the zero vector"),
              std::string::npos);
    EXPECT_NE(error(head + R"("lights": [{"type": "point", "position": [0, 0, 0], "intensity": -1}]})")
                  .find("lights[0].intensity: expected a finite number"),
              std::string::npos);
    EXPECT_NE(error(head + R"("lights": [{"type": "point", "position": [0, 0, 0], "colour": 1}]})")
                  .find("lights[0].colour: unknown key"),
              std::string::npos);
    EXPECT_NE(error(head + R"("light": [0, 1, 0], "lights": [{"type": "point", "position": [0, 0, 0]}]})")
                  .find("lights: give either"),
              std::string::npos);
    std::string many = head + R"("lights": [)";
    for (int i = 0; i < 5; ++i) many += std::string(i ? ", " : "") + R"({"type": "point", "position": [0, 0, 0]})";
    EXPECT_NE(error(many + "]}").find("lights: 5 lights; at most 4"), std::string::npos);
}

TEST_F(SceneFileTest, ProceduralMergedFirstWithLightAndCamera) {
    const Scene cornell = makeProceduralScene("cornell");
    const SceneFile f = loadSceneFile(write("scene.json", R"({
        "procedural": "cornell",
        "meshes": [{"file": "tri.obj", "transform": {"translate": [100, 100, 100]}}],
        "light": [278, 500, 279.5],
        "camera": {"eye": [278, 273, 800], "target": [278, 273, 0], "fov": 39.3}
    })"));
    const Scene& s = f.scene;
    expectValidScene(s);
    ASSERT_EQ(s.triangles.size(), cornell.triangles.size() + 1);
    for (size_t i = 0; i < cornell.triangles.size(); ++i) {
        ASSERT_EQ(s.triangles[i], cornell.triangles[i]);
        ASSERT_EQ(s.materialIds[i], cornell.materialIds[i]);
    }
    EXPECT_EQ(s.vertices[s.triangles.back()[1]], glm::vec3(101, 100, 100));
    EXPECT_TRUE(s.hasLight);
    EXPECT_EQ(s.light, glm::dvec3(278, 500, 279.5));
    EXPECT_TRUE(s.lights.empty());  // the file's light replaces the box's lamp
    ASSERT_TRUE(f.camera.has_value());
    EXPECT_EQ(f.camera->eye, glm::dvec3(278, 273, 800));
    EXPECT_EQ(f.camera->target, glm::dvec3(278, 273, 0));
    EXPECT_EQ(f.camera->up, glm::dvec3(0, 1, 0));  // default
    EXPECT_DOUBLE_EQ(f.camera->fovDeg, 39.3);
}

// Mesh paths are relative to the JSON file's folder, not the working directory; absolute paths
// work as they are.
TEST_F(SceneFileTest, PathsRelativeToTheSceneFile) {
    write("sub/deeper/mesh.obj", kTriangle);
    const std::string json = write("sub/scene.json", R"({"meshes": [{"file": "deeper/mesh.obj"},
        {"file": ")" + (dir_ / "tri.obj").string() + R"("}, {"file": "../quad.obj"}]})");
    const fs::path cwd = fs::current_path();
    fs::current_path(fs::temp_directory_path());
    const SceneFile f = loadSceneFile(json);
    fs::current_path(cwd);
    EXPECT_EQ(f.scene.triangles.size(), 4u);
}

TEST_F(SceneFileTest, TextEncodingsAndWhiteSpace) {
    const std::string body = "{\r\n\t\"meshes\": [ {\"file\": \"tri.obj\"} ]\r\n}\r\n";
    EXPECT_EQ(loadSceneFile(write("bom.json", "\xEF\xBB\xBF" + body)).scene.triangles.size(), 1u);
    std::string utf16 = "\xFF\xFE";
    for (char c : body) utf16 += std::string{c, '\0'};
    EXPECT_EQ(loadSceneFile(write("utf16.json", utf16)).scene.triangles.size(), 1u);
}

// Syntax errors: FILE:LINE:COLUMN, the column pointing at the offending byte.
TEST_F(SceneFileTest, SyntaxErrorsGiveLineAndColumn) {
    struct Case {
        std::string json, where, what;
    };
    const std::vector<Case> cases = {
        {"", ":1:1:", "unexpected end of input"},
        {"{\n  \"meshes\": [\n    {\"file\": \"tri.obj\",},\n  ]\n}", ":3:24:", "unexpected '}'"},
        {"{\"meshes\": [{\"file\": \"tri.obj\"}]", ":1:33:", "unexpected end of input"},
        {"{\"meshes\": []} trailing", ":1:18:", "expected end of input"},
        {"{'meshes': []}", ":1:2:", "invalid literal"},
        {"{\n\"light\": [1, 2, NaN]}", ":2:17:", "invalid literal"},
        {"{\n\n \"light\": [1e400, 0, 0]}", ":3:12:", "number overflow"},
        {"{\"light\": [1, 2, 3] // comment\n}", ":1:21:", "invalid literal"},
        {"{\"procedural\": \"corn\xff\"}", ":1:21:", "UTF-8"},
        {"{\"procedural\": \"a\nb\"}", ":1:18:", "control character"},
    };
    for (const Case& c : cases) {
        const std::string msg = error(c.json);
        EXPECT_EQ(msg.rfind(c.where, 0), 0u) << c.json << "\n -> " << msg;
        EXPECT_CONTAINS(msg, c.what);
    }
}

TEST_F(SceneFileTest, BinaryAndMissingFilesAndDirectories) {
    EXPECT_CONTAINS(error(std::string("{\"meshes\": [\0]}", 15)), ":1: binary data (byte 0x00 at offset 12)");
    try {
        loadSceneFile((dir_ / "nope.json").string());
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_CONTAINS(e.what(), "nope.json: no such file");
    }
    fs::create_directory(dir_ / "dir.json");
    try {
        loadSceneFile((dir_ / "dir.json").string());
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_CONTAINS(e.what(), "dir.json: is a directory");
    }
}

// Value errors: ": KEY.PATH: problem", with the valid range where there is one.
TEST_F(SceneFileTest, ValueErrorsNameTheKeyPath) {
    struct Case {
        std::string json, expected;
    };
    const std::string tri = R"({"file": "tri.obj"})";
    std::string nested = "1";
    for (int i = 0; i < 40; ++i) nested = R"({"a": )" + nested + "}";
    const std::vector<Case> cases = {
        {"[]", ": top level: expected an object, got an array"},
        {"{}", ": top level: no geometry"},
        {R"({"meshes": []})", ": top level: no geometry"},
        {R"({"mesh": []})", ": mesh: unknown key (known here: procedural, meshes, light, lights, camera)"},
        {R"({"meshes": {}})", ": meshes: expected an array of meshes, got an object"},
        {R"({"meshes": [7]})", ": meshes[0]: expected an object, got a number"},
        {R"({"meshes": [{}]})", ": meshes[0]: missing required key 'file'"},
        {R"({"meshes": [{"file": 3}]})", ": meshes[0].file: expected a string, got a number"},
        {R"({"meshes": [{"file": ""}]})", ": meshes[0].file: expected a non-empty string"},
        {R"({"meshes": [{"file": "a\u0000b"}]})", ": meshes[0].file: string contains control characters"},
        {R"({"meshes": [{"file": "tri.obj", "File": "x"}]})", ": meshes[0].File: unknown key"},
        {R"({"meshes": [{"file": "tri.obj", "file": "x"}]})", ": meshes[0].file: duplicate key"},
        {R"({"meshes": [)" + tri + R"(, {"file": "tri.obj", "transform": {"scale": 0}}]})",
         ": meshes[1].transform.scale: expected a finite number in [1e-06, 1000000], got 0"},
        {R"({"meshes": [{"file": "tri.obj", "transform": {"scale": -1}}]})", ": meshes[0].transform.scale: "},
        {R"({"meshes": [{"file": "tri.obj", "transform": {"scale": 1e30}}]})",
         ": meshes[0].transform.scale: expected a finite number in [1e-06, 1000000], got 1e+30"},
        {R"({"meshes": [{"file": "tri.obj", "transform": {"scale": "2"}}]})",
         ": meshes[0].transform.scale: expected a number or an array of 3 numbers"},
        {R"({"meshes": [{"file": "tri.obj", "transform": {"scale": [1, 0, 1]}}]})",
         ": meshes[0].transform.scale[1]: expected a finite number in [1e-06, 1000000], got 0"},
        {R"({"meshes": [{"file": "tri.obj", "transform": {"translate": [1, 2]}}]})",
         ": meshes[0].transform.translate: expected an array of 3 numbers in [-1e+09, 1e+09], got an array of 2"},
        {R"({"meshes": [{"file": "tri.obj", "transform": {"translate": [1, 2, 1e10]}}]})",
         ": meshes[0].transform.translate[2]: expected a finite number in [-1e+09, 1e+09], got 1e+10"},
        {R"({"meshes": [{"file": "tri.obj", "transform": {"translate": [1, null, 3]}}]})",
         ": meshes[0].transform.translate[1]: expected a number in [-1e+09, 1e+09], got null"},
        {R"({"meshes": [{"file": "tri.obj", "transform": {"rotate": 1}}]})",
         ": meshes[0].transform.rotate: unknown key (known here: scale, translate)"},
        {R"({"meshes": [{"file": "tri.obj", "material": {"albedo": [1, 1, 1.5]}}]})",
         ": meshes[0].material.albedo[2]: expected a finite number in [0, 1], got 1.5"},
        {R"({"meshes": [{"file": "tri.obj", "material": {"colour": [1, 1, 1]}}]})",
         ": meshes[0].material.colour: unknown key (known here: name, albedo, specular, shininess, mirror, transmission, ior, filter, emission, emission_front_only, texture, uv_scale)"},
        {R"({"meshes": [{"file": "tri.obj", "material": {"emission": 2, "emission_front_only": 1}}]})",
         ": meshes[0].material.emission_front_only: expected true or false, got a number"},
        {R"({"procedural": "nope"})", ": procedural: unknown scene 'nope'"},
        {R"({"procedural": "random:0"})", ": procedural: procedural scene 'random:0': count must be"},
        {R"({"procedural": ["cornell"]})", ": procedural: expected a string, got an array"},
        {R"({"procedural": "cornell", "light": [0, true, 0]})", ": light[1]: expected a number"},
        {R"({"procedural": "cornell", "light": "up"})", ": light: expected an array of 3 numbers"},
        {R"({"procedural": "cornell", "camera": []})", ": camera: expected an object, got an array"},
        {R"({"procedural": "cornell", "camera": {"eye": [0, 0, 1]}})", ": camera: missing required key 'target'"},
        {R"({"procedural": "cornell", "camera": {"eye": [0, 0, 1], "target": [0, 0, 1]}})",
         ": camera: eye and target must differ"},
        {R"({"procedural": "cornell", "camera": {"eye": [0, 0, 1], "target": [0, 0, 0], "up": [0, 0, 0]}})",
         ": camera.up: must not be the zero vector"},
        {R"({"procedural": "cornell", "camera": {"eye": [0, 0, 1], "target": [0, 0, 0], "up": [1e-200, 0, 0]}})",
         ": camera.up: must not be the zero vector"},
        {R"({"procedural": "cornell", "camera": {"eye": [0, 0, 1], "target": [0, 0, 0], "up": [0, 0, -3]}})",
         ": camera.up: must not be parallel to the view direction"},
        {R"({"procedural": "cornell", "camera": {"eye": [0, 0, 1], "target": [0, 0, 0], "fov": 180}})",
         ": camera.fov: expected a finite number in (0, 180), got 180"},
        {R"({"procedural": "cornell", "camera": {"eye": [0, 0, 1], "target": [0, 0, 0], "fov": 0}})",
         ": camera.fov: expected a finite number in (0, 180), got 0"},
        {R"({"procedural": "cornell", "camera": {"eye": [0, 0, 1], "target": [0, 0, 0], "zoom": 2}})",
         ": camera.zoom: unknown key (known here: eye, target, up, fov)"},
        {R"({"procedural": "cornell", "\"odd\nkey": 1})", R"(: ["\"odd\nkey"]: unknown key)"},
        {R"({"procedural": "cornell", "a": {"b": [[{"c": 1, "c": 2}]]}})", ": a.b[0][0].c: duplicate key"},
        {std::string(40, '[') + std::string(40, ']'), ": [0][0][0]"},
        {R"({"x": )" + nested + "}", ": x.a.a.a.a"},
    };
    for (const Case& c : cases) {
        const std::string msg = error(c.json);
        EXPECT_EQ(msg.rfind(c.expected, 0), 0u) << c.json << "\n -> " << msg;
    }
}

// Referenced files: each mesh error names the scene file, the key and the OBJ's own problem
// (with its line where there is one).
TEST_F(SceneFileTest, MeshFileErrors) {
    fs::create_directory(dir_ / "adir.obj");
    write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
    write("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
    write("empty.obj", "");
    write("inner.json", R"({"procedural": "cornell"})");
    write("huge.obj", "v 0 0 0\nv 3e38 0 0\nv 0 1 0\nf 1 2 3\n");
    const std::string obj = (dir_ / "").string();
    struct Case {
        std::string file, expected;
    };
    const std::vector<Case> cases = {
        {"missing.obj", ": meshes[0].file: " + obj + "missing.obj: no such file"},
        {"adir.obj", ": meshes[0].file: " + obj + "adir.obj: is a directory"},
        {"bad.obj", ": meshes[0].file: " + obj + "bad.obj:4: face index 7 out of range"},
        {"nan.obj", ": meshes[0].file: " + obj + "nan.obj:2: vertex coordinate 'nan' is not a finite number"},
        {"empty.obj", ": meshes[0].file: " + obj + "empty.obj: no triangles"},
        {"inner.json", ": meshes[0].file: a scene file cannot include another scene file"},
    };
    for (const Case& c : cases) {
        const std::string msg = error(R"({"meshes": [{"file": ")" + c.file + R"("}]})");
        EXPECT_EQ(msg.rfind(c.expected, 0), 0u) << c.file << "\n -> " << msg;
    }
    EXPECT_EQ(error(R"({"meshes": [{"file": "huge.obj", "transform": {"scale": 10}}]})").rfind(
                  ": meshes[0].transform: transform moves vertex coordinates out of single-precision range", 0),
              0u);
}

// Every mesh placement costs memory, so their number is bounded (one file is loaded once,
// however often it is placed).
TEST_F(SceneFileTest, MeshCountLimit) {
    std::string many = R"({"meshes": [)";
    for (size_t i = 0; i < kMaxSceneMeshes; ++i) many += std::string(i ? "," : "") + R"({"file": "tri.obj"})";
    const Scene s = loadSceneFile(write("many.json", many + "]}")).scene;
    EXPECT_EQ(s.triangles.size(), kMaxSceneMeshes);
    EXPECT_CONTAINS(error(many + R"(, {"file": "tri.obj"}]})"), ": meshes: 4097 meshes; at most 4096 are allowed");
}

// A placed mesh adds only the vertices its triangles use (so an OBJ full of unused vertices
// placed many times stays small), in their order.
TEST_F(SceneFileTest, UnusedVerticesAreNotCopied) {
    std::string obj;
    for (int i = 0; i < 1000; ++i) obj += "v " + std::to_string(i) + " 0 0\n";
    write("sparse.obj", obj + "f 10 500 -1\n");
    const Scene s = loadSceneFile(write("scene.json", R"({"meshes": [{"file": "sparse.obj"},
        {"file": "sparse.obj", "transform": {"translate": [0, 1, 0]}}]})")).scene;
    expectValidScene(s);
    ASSERT_EQ(s.vertices.size(), 6u);
    EXPECT_EQ(s.vertices[s.triangles[0][1]], glm::vec3(499, 0, 0));
    EXPECT_EQ(s.vertices[s.triangles[1][2]], glm::vec3(999, 1, 0));
}

// Random edits of a valid file: every outcome is a valid scene or a gt::Error.
TEST_F(SceneFileTest, MutationFuzzNeverCrashes) {
    const std::string original = R"({"procedural": "cornell", "meshes": [{"file": "quad.obj",
        "material": {"name": "m", "albedo": [0.5, 0.5, 0.5]}, "transform": {"scale": [1, 2, 3],
        "translate": [0, 1e3, -5]}}], "light": [1, 2, 3], "camera": {"eye": [0, 0, 9],
        "target": [0, 0, 0], "up": [0, 1, 0], "fov": 60}})";
    const std::string alphabet = "{}[],:\"\\ \n0123456789.eE+-tfnul\xff\x01";
    uint64_t x = 0x2545F4914F6CDD1Dull;
    auto rnd = [&](size_t n) {
        x ^= x << 13, x ^= x >> 7, x ^= x << 17;
        return size_t(x % n);
    };
    int loaded = 0, rejected = 0;
    for (int iter = 0; iter < 3000; ++iter) {
        std::string s = original;
        for (int e = 1 + int(rnd(4)); e > 0 && !s.empty(); --e) {
            const size_t at = rnd(s.size());
            switch (rnd(3)) {
                case 0: s[at] = alphabet[rnd(alphabet.size())]; break;
                case 1: s.erase(at, 1 + rnd(8)); break;
                default: s.insert(at, 1, alphabet[rnd(alphabet.size())]); break;
            }
        }
        const std::string path = write("fuzz.json", s);
        try {
            const SceneFile f = loadSceneFile(path);
            expectValidScene(f.scene);
            ++loaded;
        } catch (const Error& e) {
            ASSERT_EQ(std::string(e.what()).rfind(path, 0), 0u) << e.what();
            ++rejected;
        }
    }
    EXPECT_GT(loaded, 0);
    EXPECT_GT(rejected, 0);
}

}  // namespace
}  // namespace gt

namespace gt {
namespace {

// The project's own scene files (assets/scenes/) load, hold their procedural scene, and frame
// it: the camera looks at a point inside the scene's box.
TEST(AssetSceneFiles, LoadAndLookAtTheirScene) {
    const std::filesystem::path dir = std::filesystem::path(GT_SOURCE_DIR) / "assets" / "scenes";
    size_t files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        if (entry.path().extension() != ".json") continue;
        ++files;
        SCOPED_TRACE(entry.path().string());
        const SceneFile f = loadSceneFile(entry.path().string());
        EXPECT_GT(f.scene.triangles.size(), 0u);
        ASSERT_TRUE(f.camera.has_value()) << "a scene file here should carry the camera that shows its scene";
        const Bounds b = f.scene.bounds();
        const glm::dvec3 t = f.camera->target;
        for (int k = 0; k < 3; ++k) {
            EXPECT_GE(t[k], double(b.lo[k]));
            EXPECT_LE(t[k], double(b.hi[k]));
        }
    }
    EXPECT_GE(files, 4u);
}

}  // namespace
}  // namespace gt
