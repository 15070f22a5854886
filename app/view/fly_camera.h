#pragma once
// The window's fly camera: a position and a view direction turned by yaw (about the scene's up
// vector) and pitch, moved in the view's own frame. Motion is speed x elapsed time, so it does
// not depend on the frame rate; the speed starts from the scene's size.
#include <string>

#include <glm/glm.hpp>

#include "scene/camera.h"

namespace gt::app {

// What moves the camera this frame: held keys (-1, 0, 1 per axis), the mouse-look delta in
// pixels (while the right button is held) and the scroll wheel's clicks.
struct FlyInput {
    int forward = 0;   // W = +1, S = -1
    int strafe = 0;    // D = +1, A = -1
    int rise = 0;      // E = +1, Q = -1
    bool fast = false; // Shift: x4
    glm::dvec2 look{0.0};  // mouse delta, pixels
    double scroll = 0.0;   // wheel clicks (+ faster)
};

class FlyCamera {
public:
    // From a camera; `sceneSize` (the scene box's diagonal) sets the base speed.
    FlyCamera(const Camera& start, double sceneSize);

    // Applies one frame of input over dt seconds; true when the view changed.
    bool update(const FlyInput& in, double dt);
    // Back to the camera it started from (speed kept).
    void reset();

    // The current view as a Camera (target at the starting focus distance along the view).
    Camera camera() const;
    double speed() const { return baseSpeed_ * speedScale_; }  // scene units per second (without Shift)
    double speedScale() const { return speedScale_; }

    static constexpr double kLookRadiansPerPixel = 0.0025;
    static constexpr double kScrollFactor = 1.25;  // speed x this per wheel click
    static constexpr double kFastFactor = 4.0;

private:
    void turn(double yaw, double pitch);

    Camera start_;
    glm::dvec3 eye_, forward_, up_;
    double focus_ = 1.0, fov_ = 45.0;
    double baseSpeed_ = 1.0, speedScale_ = 1.0;
};

// The camera as `render` flags that reproduce it: --eye x,y,z --target x,y,z --up x,y,z --fov f,
// at full precision (17 significant digits).
std::string cameraFlags(const Camera& c);

}  // namespace gt::app
