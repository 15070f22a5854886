// The default camera: from +Z for a solid box, face on for a flat one.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scene/camera.h"
#include "scene/obj_loader.h"
#include "scene/procedural.h"
#include "scene/scene.h"

namespace gt::test {
namespace {

// Where the default camera looks from: the axis direction from the box centre to the eye (the
// eye lies on one axis through the centre).
glm::dvec3 viewFrom(const Camera& c) {
    const glm::dvec3 d = c.eye - c.target;
    return glm::dvec3(d.x > 0.0, d.y > 0.0, d.z > 0.0) * glm::dvec3(d.y == 0.0 && d.z == 0.0, d.x == 0.0 && d.z == 0.0,
                                                                    d.x == 0.0 && d.y == 0.0);
}

TEST(DefaultCamera, SolidBoxFromPlusZ) {
    Boundsd box;
    box.extend(glm::dvec3(-1, -2, -0.5));
    box.extend(glm::dvec3(3, 2, 0.5));
    const Camera c = Camera::defaultFor(box, 64, 64);
    EXPECT_EQ(viewFrom(c), glm::dvec3(0, 0, 1));
    EXPECT_EQ(c.target, glm::dvec3(1, 0, 0));
    EXPECT_EQ(c.up, glm::dvec3(0, 1, 0));
}

// A sheet in a plane x = const (an OBJ of one flat polygon) seen edge-on from +Z shows nothing:
// the camera looks at it along x; one in y = const (a floor) from above at 45 degrees, up +Y. A
// sheet in z = const stays seen from +Z.
TEST(DefaultCamera, FlatBoxFaceOn) {
    auto camFor = [](glm::dvec3 lo, glm::dvec3 hi) {
        Boundsd box;
        box.extend(lo);
        box.extend(hi);
        return Camera::defaultFor(box, 64, 48);
    };
    const Camera x = camFor({-1.146, 1.6, 1.7}, {-1.146, 3.1, 3.0});
    EXPECT_EQ(viewFrom(x), glm::dvec3(1, 0, 0));
    EXPECT_EQ(x.up, glm::dvec3(0, 1, 0));
    const Camera y = camFor({0, 5, 0}, {10, 5.001, 10});
    const glm::dvec3 fromY = glm::normalize(y.eye - y.target);
    EXPECT_NEAR(fromY.x, 0.0, 1e-12);
    EXPECT_NEAR(fromY.y, std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(fromY.z, std::sqrt(0.5), 1e-12);
    EXPECT_EQ(y.up, glm::dvec3(0, 1, 0));
    EXPECT_EQ(viewFrom(camFor({0, 0, 2}, {4, 4, 2})), glm::dvec3(0, 0, 1));
    // Thin but not flat (1 % of the largest extent): still from +Z.
    EXPECT_EQ(viewFrom(camFor({0, 0, 0}, {0.01, 1, 1})), glm::dvec3(0, 0, 1));
}

// A room open on one side with its walls facing inward is looked into through the opening: the
// procedural Cornell box is open toward +Z (the default side); the same box mirrored in z (its
// winding turned back, so the walls still face inward) toward -Z, and is seen from there; a
// closed scene stays seen from +Z.
TEST(DefaultCamera, OpenRoomSeenThroughItsOpening) {
    const Scene box = makeProceduralScene("cornell:point");
    EXPECT_EQ(box.openSide(), glm::dvec3(0, 0, 1));
    EXPECT_EQ(box.defaultCamera(64, 64), Camera::defaultFor(box.worldBounds(), 64, 64));

    Scene mirrored = box;
    std::vector<glm::dvec3> world;
    for (const glm::vec3& v : box.vertices) world.push_back(glm::dvec3(v.x, v.y, -v.z));
    for (glm::uvec3& t : mirrored.triangles) std::swap(t.y, t.z);
    mirrored.setWorldVertices(world);
    EXPECT_EQ(mirrored.openSide(), glm::dvec3(0, 0, -1));
    const Camera c = mirrored.defaultCamera(64, 64);
    EXPECT_LT(c.eye.z, c.target.z);
    EXPECT_EQ(c.eye.x, c.target.x);
    EXPECT_EQ(c.up, glm::dvec3(0, 1, 0));

    EXPECT_EQ(makeProceduralScene("sphereflake:1").openSide(), glm::dvec3(0, 0, 1));
    EXPECT_EQ(makeProceduralScene("random:500").openSide(), glm::dvec3(0, 0, 1));
}

// The Cornell box OBJ of ../shared/assets keeps the published orientation (open toward -Z).
TEST(DefaultCamera, CornellBoxObjSeenFromItsOpenSide) {
    const std::string path = std::string(GT_SHARED_ASSETS) + "/cornell_box.obj";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "needs " << path;
    const Scene s = loadObj(path);
    EXPECT_EQ(s.openSide(), glm::dvec3(0, 0, -1));
}

}  // namespace
}  // namespace gt::test
