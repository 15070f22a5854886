#include "view/fly_camera.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace gt::app {

namespace {

// v turned by `angle` radians about the unit axis k (Rodrigues).
glm::dvec3 rotate(const glm::dvec3& v, const glm::dvec3& k, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    return v * c + glm::cross(k, v) * s + k * glm::dot(k, v) * (1.0 - c);
}

}  // namespace

FlyCamera::FlyCamera(const Camera& start, double sceneSize) : start_(start) {
    // A third of the scene per second: a few seconds to cross it.
    baseSpeed_ = std::max(sceneSize, 1e-30) / 3.0;
    reset();
}

void FlyCamera::reset() {
    eye_ = start_.eye;
    const glm::dvec3 d = start_.target - start_.eye;
    focus_ = glm::length(d);
    forward_ = d / focus_;
    up_ = glm::normalize(start_.up);
    fov_ = start_.fovDeg;
}

void FlyCamera::turn(double yaw, double pitch) {
    // Yaw about the up vector; pitch about the view's right axis, kept 1 degree off the poles.
    forward_ = glm::normalize(rotate(forward_, up_, -yaw));
    const double limit = glm::radians(89.0);
    const double current = std::asin(std::clamp(glm::dot(forward_, up_), -1.0, 1.0));
    const double next = std::clamp(current - pitch, -limit, limit);
    const glm::dvec3 right = glm::normalize(glm::cross(forward_, up_));
    forward_ = glm::normalize(rotate(forward_, right, next - current));
}

bool FlyCamera::update(const FlyInput& in, double dt) {
    bool changed = false;
    if (in.scroll != 0.0) speedScale_ = std::clamp(speedScale_ * std::pow(kScrollFactor, in.scroll), 1e-4, 1e4);
    if (in.look.x != 0.0 || in.look.y != 0.0) {
        turn(in.look.x * kLookRadiansPerPixel, in.look.y * kLookRadiansPerPixel);
        changed = true;
    }
    if (in.forward || in.strafe || in.rise) {
        const glm::dvec3 right = glm::normalize(glm::cross(forward_, up_));
        glm::dvec3 move = double(in.forward) * forward_ + double(in.strafe) * right + double(in.rise) * up_;
        const double len = glm::length(move);
        if (len > 0.0) {
            const double distance = speed() * (in.fast ? kFastFactor : 1.0) * dt;
            eye_ += move / len * distance;
            changed = changed || distance > 0.0;
        }
    }
    return changed;
}

Camera FlyCamera::camera() const {
    Camera c;
    c.eye = eye_;
    c.target = eye_ + forward_ * focus_;
    c.up = up_;
    c.fovDeg = fov_;
    return c;
}

std::string cameraFlags(const Camera& c) {
    char buf[512];
    std::snprintf(buf, sizeof buf, "--eye %.17g,%.17g,%.17g --target %.17g,%.17g,%.17g --up %.17g,%.17g,%.17g --fov %.17g",
                  c.eye.x, c.eye.y, c.eye.z, c.target.x, c.target.y, c.target.z, c.up.x, c.up.y, c.up.z, c.fovDeg);
    return buf;
}

}  // namespace gt::app
