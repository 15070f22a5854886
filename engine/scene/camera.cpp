#include "scene/camera.h"

#include <algorithm>
#include <cmath>

namespace gt {

namespace {

Camera lookAtFromPlusZ(const glm::dvec3& c, double radius, uint32_t width, uint32_t height, double fovDeg) {
    Camera cam;
    cam.fovDeg = fovDeg;
    radius = std::max(radius, 1e-30);
    const double halfV = 0.5 * fovDeg * M_PI / 180.0;
    const double aspect = double(width) / double(height);
    const double halfH = std::atan(std::tan(halfV) * aspect);
    const double half = std::min(halfV, halfH);
    cam.target = c;
    cam.eye = c + glm::dvec3(0.0, 0.0, radius / std::sin(half));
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
    return lookAtFromPlusZ(glm::dvec3(box.center()), 0.5 * glm::length(glm::dvec3(box.extent())), width, height, fovDeg);
}

Camera Camera::defaultFor(const Boundsd& box, uint32_t width, uint32_t height, double fovDeg) {
    if (box.empty()) return emptyBoxCamera(fovDeg);
    return lookAtFromPlusZ(box.center(), 0.5 * glm::length(box.extent()), width, height, fovDeg);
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
