#pragma once
// The scene and camera flags every command that traces shares (render, bench, and the window):
// which scene, where the camera is, where the light is.
#include <optional>
#include <string>

#include "scene/camera.h"
#include "scene/scene.h"

namespace CLI {
class App;
}

namespace gt::app {

// A procedural scene name (with optional ":params"), a scene file (.json) or an OBJ file.
// A scene file's camera, if it has one, goes to *camera when camera is not null.
Scene loadScene(const std::string& name, std::optional<Camera>* camera = nullptr);

// --scene (procedural name, OBJ or scene file), --device and --validation: what every command
// that traces registers the same way.
void addSceneFlag(CLI::App* app, std::string& scene);
void addDeviceFlags(CLI::App* app, std::string& device, bool& validation);

struct CameraFlags {
    std::string eye, target, up = "0,1,0";
    double fov = 45.0;
    std::string light;  // point light position x,y,z ('' = the scene's own, else its default)
    bool fovGiven = false, upGiven = false;  // set by noteGiven() after parsing
};
void addCameraFlags(CLI::App* app, CameraFlags& f);
// After parsing: which of --fov / --up were on the command line (they override a scene file's).
void noteGiven(const CLI::App* app, CameraFlags& f);
// Checks the values (before any work is done).
void checkCameraFlags(const CameraFlags& f);
// The camera for an image of width x height: the flags, else the scene file's camera, else the
// default view of the scene's box. A scene file's camera is used unless --eye or --target is
// given; --fov and --up, where given, override its values.
Camera resolveCamera(const CameraFlags& f, const Scene& scene, const std::optional<Camera>& fileCamera, uint32_t width,
                     uint32_t height);
// --light, where given, replaces the scene's light.
void applyLight(const CameraFlags& f, Scene& scene);

}  // namespace gt::app
