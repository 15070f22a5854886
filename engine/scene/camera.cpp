#include "scene/camera.h"

#include <algorithm>
#include <cmath>

namespace gt {

namespace {

// The axis a box is flat across (its extent there at most kFlatFraction of its largest: a plane,
// a sheet, a wall seen edge-on shows nothing), or -1. A flat box is looked at face on: from +Z,
// from +X, or for a sheet across y (a floor, a terrain) from above at 45 degrees, so that the
// camera's up stays +Y (the window flies about it).
constexpr double kFlatFraction = 1e-3;

int flatAxis(const glm::dvec3& extent) {
    const double largest = std::max({extent.x, extent.y, extent.z});
    if (extent.z <= kFlatFraction * largest) return 2;
    if (extent.x <= kFlatFraction * largest) return 0;
    if (extent.y <= kFlatFraction * largest) return 1;
    return -1;
}

Camera lookAt(const glm::dvec3& c, const glm::dvec3& extent, glm::dvec3 from, uint32_t width, uint32_t height,
              double fovDeg) {
    Camera cam;
    cam.fovDeg = fovDeg;
    const double radius = std::max(0.5 * glm::length(extent), 1e-30);
    const double halfV = 0.5 * fovDeg * M_PI / 180.0;
    const double aspect = double(width) / double(height);
    const double halfH = std::atan(std::tan(halfV) * aspect);
    const double half = std::min(halfV, halfH);
    const int flat = flatAxis(extent);
    if (flat == 0) from = {1.0, 0.0, 0.0};
    if (flat == 1) from = glm::normalize(glm::dvec3(0.0, 1.0, 1.0));
    if (flat == 2) from = {0.0, 0.0, 1.0};
    cam.target = c;
    cam.eye = c + from * (radius / std::sin(half));
    cam.up = {0.0, 1.0, 0.0};
    return cam;
}

Camera emptyBoxCamera(double fovDeg) {
    Camera cam;
    cam.fovDeg = fovDeg;
    return cam;
}

}  // namespace

// Centre and extent in the box's own precision (a float box as it always was: the same camera).
Camera Camera::defaultFor(const Bounds& box, uint32_t width, uint32_t height, double fovDeg) {
    if (box.empty()) return emptyBoxCamera(fovDeg);
    return lookAt(glm::dvec3(box.center()), glm::dvec3(box.extent()), {0.0, 0.0, 1.0}, width, height, fovDeg);
}

Camera Camera::defaultFor(const Boundsd& box, uint32_t width, uint32_t height, double fovDeg) {
    if (box.empty()) return emptyBoxCamera(fovDeg);
    return lookAt(box.center(), box.extent(), {0.0, 0.0, 1.0}, width, height, fovDeg);
}

Camera Camera::defaultFrom(const Boundsd& box, const glm::dvec3& from, uint32_t width, uint32_t height, double fovDeg) {
    if (box.empty()) return emptyBoxCamera(fovDeg);
    return lookAt(box.center(), box.extent(), from, width, height, fovDeg);
}

Camera::Basis Camera::basis(uint32_t width, uint32_t height) const {
    const double tanHalf = std::tan(0.5 * fovDeg * M_PI / 180.0);
    const double aspect = double(width) / double(height);
    Basis b;
    b.f = glm::normalize(target - eye);
    const glm::dvec3 r = glm::normalize(glm::cross(b.f, up));
    const glm::dvec3 u = glm::cross(r, b.f);
    b.r = r * (tanHalf * aspect);
    b.u = u * tanHalf;
    return b;
}

glm::dvec3 Camera::direction(const Basis& b, uint32_t x, uint32_t y, uint32_t width,
                             uint32_t height) const {
    return directionAt(b, x, y, 0.5, 0.5, width, height);
}

glm::dvec3 Camera::directionAt(const Basis& b, uint32_t x, uint32_t y, double ax, double ay, uint32_t width,
                               uint32_t height) const {
    const double sx = 2.0 * (x + ax) / width - 1.0;
    const double sy = 1.0 - 2.0 * (y + ay) / height;
    return glm::normalize(b.f + sx * b.r + sy * b.u);
}

}  // namespace gt
