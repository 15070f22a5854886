// The default camera: from +Z for a solid box, face on for a flat one.
#include <cmath>

#include <gtest/gtest.h>

#include "scene/camera.h"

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

}  // namespace
}  // namespace gt::test
