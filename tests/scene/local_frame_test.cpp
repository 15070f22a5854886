// The scene's local frame (scene.h): the origin rule, vertices subtracted in double and rounded
// once, the OBJ loader's and the scene file's double-precision placement, procedural scenes,
// and which queries are world.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "scene/camera.h"
#include "scene/obj_loader.h"
#include "scene/procedural.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace fs = std::filesystem;

namespace gt {
namespace {

class LocalFrameTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() / ("gt-frame-" + std::to_string(::getpid()) + "-" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }
    std::string write(const std::string& name, const std::string& text) {
        const std::string path = (dir_ / name).string();
        std::ofstream(path) << text;
        return path;
    }
    fs::path dir_;
};

Boundsd box(glm::dvec3 lo, glm::dvec3 hi) {
    Boundsd b;
    b.extend(lo);
    b.extend(hi);
    return b;
}

TEST(LocalFrame, OriginRule) {
    EXPECT_EQ(chooseLocalOrigin(Boundsd{}), glm::dvec3(0.0));
    // Near the world origin (|centre| at most the largest extent): 0, per axis.
    EXPECT_EQ(chooseLocalOrigin(box({0, 0, 0}, {556, 548.8, 559.2})), glm::dvec3(0.0));
    EXPECT_EQ(chooseLocalOrigin(box({-1, -1, -1}, {1, 1, 1})), glm::dvec3(0.0));
    // Far on two axes: the centre rounded to float there, 0 on the near one.
    const glm::dvec3 o = chooseLocalOrigin(box({100000.1, 0.5, -2e6 - 3}, {100002.3, 1.5, -2e6 + 1}));
    EXPECT_EQ(o.x, double(float(100001.2)));
    EXPECT_EQ(o.y, 0.0);
    EXPECT_EQ(o.z, double(float(-2e6 - 1)));
}

TEST(LocalFrame, VerticesMovedInDoubleAndRoundedOnce) {
    // Two vertices 1e-4 apart at 1e5 (world floats there are 0.0078 apart, so they would merge)
    // stay apart in the local frame, each within half a local ulp of world − origin.
    Scene s;
    s.materials.push_back({});
    s.triangles = {{0, 1, 2}};
    s.materialIds = {0};
    const std::vector<glm::dvec3> world = {{1e5 + 0.0001, 2e5, 3e5}, {1e5 + 0.0002, 2e5, 3e5}, {1e5, 2e5 + 0.01, 3e5 + 0.01}};
    s.setWorldVertices(world);
    EXPECT_NE(s.origin, glm::dvec3(0.0));
    for (size_t i = 0; i < world.size(); ++i) {
        const glm::dvec3 local = world[i] - s.origin;
        for (int k = 0; k < 3; ++k) EXPECT_EQ(s.vertices[i][k], float(local[k])) << i << "," << k;
    }
    EXPECT_NE(s.vertices[0], s.vertices[1]);
    EXPECT_EQ(glm::vec3(world[0]), glm::vec3(world[1])) << "as world floats the two would merge";
    // Frames of the queries: local bounds small, world bounds at 1e5, bounds() rounded outward.
    const Bounds l = s.localBounds();
    EXPECT_LT(std::max({std::abs(l.lo.x), std::abs(l.hi.x), std::abs(l.lo.y), std::abs(l.hi.z)}), 0.1f);
    const Boundsd w = s.worldBounds();
    EXPECT_NEAR(w.lo.x, 1e5, 1e-6);
    EXPECT_NEAR(w.hi.z, 3e5 + 0.01, 1e-6);
    const Bounds f = s.bounds();
    for (int k = 0; k < 3; ++k) {
        EXPECT_LE(double(f.lo[k]), w.lo[k]);
        EXPECT_GE(double(f.hi[k]), w.hi[k]);
    }
    // The default light and camera are world.
    const glm::dvec3 light = s.lightPosition();
    EXPECT_NEAR(light.x, w.center().x, 0.1);
    EXPECT_GT(light.z, w.hi.z);
    const Camera cam = Camera::defaultFor(s.worldBounds(), 64, 48);
    EXPECT_NEAR(cam.target.x, w.center().x, 1e-9);
    EXPECT_NEAR(cam.target.y, w.center().y, 1e-9);
    // Moving the origin keeps the world positions.
    Scene t = s;
    t.setOrigin(glm::dvec3(0.0));
    for (size_t i = 0; i < world.size(); ++i) EXPECT_NEAR(t.toWorld(t.vertices[i]).x, world[i].x, 0.008);
    EXPECT_TRUE(t.recentre());
    EXPECT_NE(t.origin, glm::dvec3(0.0));
    for (size_t i = 0; i < world.size(); ++i) EXPECT_NEAR(t.toWorld(t.vertices[i]).y, world[i].y, 0.008);
}

TEST_F(LocalFrameTest, ObjParsedInDoubleFarFromTheOrigin) {
    // Vertex coordinates finer than a float resolves at 1e5 and 1e6.
    const std::string path = write("far.obj",
                                   "v 100000.0001 -200000.5 1000000.001\n"
                                   "v 100000.0002 -200000.5 1000000.002\n"
                                   "v 100000.0001 -200000.4999 1000000.003\n"
                                   "f 1 2 3\n");
    const Scene s = loadObj(path);
    EXPECT_EQ(s.origin.x, double(float(100000.00015)));
    EXPECT_EQ(s.origin.y, double(float(-200000.49995)));
    const glm::dvec3 world[3] = {{100000.0001, -200000.5, 1000000.001},
                                 {100000.0002, -200000.5, 1000000.002},
                                 {100000.0001, -200000.4999, 1000000.003}};
    // Within a few double ulps of the exact value (tinyobjloader's parser is not always
    // correctly rounded): far below the 0.008-0.06 a float resolves there.
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(double(s.vertices[i][k]), world[i][k] - s.origin[k], 1e-9) << i << "," << k;
    EXPECT_NE(s.vertices[0].x, s.vertices[1].x);
    EXPECT_NE(s.vertices[0].z, s.vertices[1].z);
    EXPECT_NE(s.vertices[0].y, s.vertices[2].y);
}

TEST_F(LocalFrameTest, SceneFilePlacesMeshesInDouble) {
    write("tri.obj", "v 0 0 0\nv 0.001 0 0\nv 0 0.001 0.0005\nf 1 2 3\n");
    const std::string json = write("far.json", R"({"meshes": [
        {"file": "tri.obj", "transform": {"translate": [1000000, -1000000, 250000]}},
        {"file": "tri.obj", "transform": {"scale": 2, "translate": [1000000.5, -1000000, 250000]}}],
        "light": [1000000, -999990, 250010]})");
    const SceneFile f = loadSceneFile(json);
    const Scene& s = f.scene;
    ASSERT_EQ(s.triangleCount(), 2u);
    EXPECT_EQ(s.origin.x, double(float(1000000.251)));  // centre of [1e6, 1e6 + 0.502], as a float
    EXPECT_EQ(s.origin.y, -1000000.0);
    EXPECT_EQ(s.origin.z, double(float(250000.0005)));
    // Each vertex: (p · scale + translate) − origin in double, rounded once.
    const glm::dvec3 p[3] = {{0, 0, 0}, {0.001, 0, 0}, {0, 0.001, 0.0005}};
    for (int m = 0; m < 2; ++m)
        for (int i = 0; i < 3; ++i) {
            const glm::dvec3 q = glm::dvec3(glm::vec3(p[i])) * (m ? 2.0 : 1.0) +
                                 glm::dvec3(m ? 1000000.5 : 1000000.0, -1000000.0, 250000.0);
            const glm::vec3 v = s.vertices[s.triangles[m][i]];
            for (int k = 0; k < 3; ++k) EXPECT_EQ(v[k], float(q[k] - s.origin[k])) << m << "," << i << "," << k;
        }
    EXPECT_NE(s.vertices[s.triangles[0][0]], s.vertices[s.triangles[0][1]]) << "a millimetre at 1e6 is kept";
    EXPECT_EQ(s.light, glm::dvec3(1000000, -999990, 250010));  // world
}

TEST(LocalFrame, ProceduralScenesStayAtTheWorldOrigin) {
    for (const char* name : {"cornell", "sphereflake:1", "teapot-stadium:500", "random:200"}) {
        const Scene s = makeProceduralScene(name);
        EXPECT_EQ(s.origin, glm::dvec3(0.0)) << name;
        const Bounds b = s.bounds(), l = s.localBounds();
        EXPECT_EQ(b.lo, l.lo) << name;
        EXPECT_EQ(b.hi, l.hi) << name;
    }
}

}  // namespace
}  // namespace gt
