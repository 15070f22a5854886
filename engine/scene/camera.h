#pragma once
// The camera model, exactly as the CLI documents it:
//   pixel (x, y), y = 0 the top row;
//   dir = normalize(f + sx·r + sy·u), f = normalize(target − eye), r = normalize(f × up), u = r × f,
//   sx = (2(x+0.5)/W − 1)·tan(fov/2)·W/H,  sy = (1 − 2(y+0.5)/H)·tan(fov/2), fov vertical.
#include <glm/glm.hpp>

#include "util/bounds.h"

namespace gt {

struct Camera {
    glm::dvec3 eye{0, 0, 1};
    glm::dvec3 target{0, 0, 0};
    glm::dvec3 up{0, 1, 0};
    double fovDeg = 45.0;
    bool operator==(const Camera&) const = default;

    // Look at the box centre from +Z at the distance where the bounding sphere fits the smaller
    // field of view (vertical when W >= H, horizontal otherwise); a box flat across x (at
    // most 1/1000 of its largest extent there) is looked at from +X, face on; one flat across y
    // from above at 45 degrees (up stays +Y). The camera is in the frame of
    // the box: give it a scene's bounds() or worldBounds() for a world camera (scene.h).
    static Camera defaultFor(const Boundsd& box, uint32_t width, uint32_t height, double fovDeg = 45.0);
    static Camera defaultFor(const Bounds& box, uint32_t width, uint32_t height, double fovDeg = 45.0);
    // The same, from the side `from` of a solid box instead of +Z: one of the unit vectors
    // ±X, ±Z (up +Y); a flat box is looked at as above whatever `from` says.
    static Camera defaultFrom(const Boundsd& box, const glm::dvec3& from, uint32_t width, uint32_t height,
                              double fovDeg = 45.0);

    struct Basis {
        glm::dvec3 f, r, u;  // r and u already scaled by tan(fov/2)·W/H and tan(fov/2)
    };
    Basis basis(uint32_t width, uint32_t height) const;
    // Normalized primary ray direction through the centre of pixel (x, y), in double precision.
    glm::dvec3 direction(const Basis& b, uint32_t x, uint32_t y, uint32_t width, uint32_t height) const;
    // Through point (x + ax, y + ay) of the image, (ax, ay) in [0, 1)^2 within the pixel.
    glm::dvec3 directionAt(const Basis& b, uint32_t x, uint32_t y, double ax, double ay, uint32_t width,
                           uint32_t height) const;
};

}  // namespace gt
