#include "scene_args.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include <CLI/CLI.hpp>

#include "cli_util.h"
#include "scene/obj_loader.h"
#include "scene/procedural.h"
#include "scene/scene_file.h"
#include "util/error.h"

namespace gt::app {

namespace {

// "*.json" (any case) names a scene file; everything else with a '.' or '/' an OBJ file.
bool isSceneFileName(const std::string& name) {
    std::string ext = std::filesystem::path(name).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](char c) { return char(std::tolower(uint8_t(c))); });
    return ext == ".json";
}

}  // namespace

Scene loadScene(const std::string& name, std::optional<Camera>* camera) {
    if (isProceduralScene(name)) return makeProceduralScene(name);
    if (isSceneFileName(name)) {
        SceneFile file = loadSceneFile(name);
        if (camera) *camera = file.camera;
        return std::move(file.scene);
    }
    if (std::filesystem::exists(name) || name.find('/') != std::string::npos || name.find('.') != std::string::npos)
        return loadObj(name);
    std::string names;
    for (const std::string& n : proceduralSceneNames()) names += " " + n;
    throw Error("--scene " + name + ": not a file and not a procedural scene (procedural:" + names + ")");
}

void addSceneFlag(CLI::App* app, std::string& scene) {
    app->add_option("--scene", scene,
                    "procedural scene name (cornell, sphereflake, teapot-stadium, random), an OBJ file or a scene file (.json)")
        ->capture_default_str();
}

void addDeviceFlags(CLI::App* app, std::string& device, bool& validation) {
    app->add_option("--device", device, "Vulkan device: index or name substring (default: best GPU, else lavapipe)");
    app->add_flag("--validation", validation, "enable Vulkan validation layers (errors fail the run)");
}

void addCameraFlags(CLI::App* app, CameraFlags& f) {
    app->add_option("--eye", f.eye, "camera position x,y,z (default: from +Z, bounding sphere fits)");
    app->add_option("--target", f.target, "point looked at x,y,z (default: box centre)");
    app->add_option("--up", f.up, "up vector x,y,z")->capture_default_str();
    app->add_option("--fov", f.fov, "vertical field of view in degrees, (0, 180)")
        ->check(numberIn(0.0, 180.0, true, true))
        ->capture_default_str();
    app->add_option("--light", f.light, "point light position x,y,z (default: the scene's light, else one above, behind and to the right of the camera)");
}

void noteGiven(const CLI::App* app, CameraFlags& f) {
    f.fovGiven = app->count("--fov") > 0;
    f.upGiven = app->count("--up") > 0;
}

void checkCameraFlags(const CameraFlags& f) {
    if (!f.eye.empty()) parseVec3("--eye", f.eye);
    if (!f.target.empty()) parseVec3("--target", f.target);
    if (!f.light.empty()) parseVec3("--light", f.light);
    if (glm::length(parseVec3("--up", f.up)) == 0.0) throw Error("--up " + f.up + ": must not be the zero vector");
}

Camera resolveCamera(const CameraFlags& f, const Scene& scene, const std::optional<Camera>& fileCamera, uint32_t width,
                     uint32_t height) {
    Camera cam = scene.defaultCamera(width, height, f.fov);
    const bool useFileCamera = fileCamera && f.eye.empty() && f.target.empty();
    if (useFileCamera) {
        cam = *fileCamera;
        if (f.fovGiven) cam.fovDeg = f.fov;
    }
    if (!f.eye.empty()) cam.eye = parseVec3("--eye", f.eye);
    if (!f.target.empty()) cam.target = parseVec3("--target", f.target);
    if (!useFileCamera || f.upGiven) cam.up = parseVec3("--up", f.up);
    const glm::dvec3 dir = cam.target - cam.eye;
    if (glm::length(dir) == 0.0) throw Error("--eye and --target must differ");
    if (glm::length(glm::cross(glm::normalize(dir), cam.up)) < 1e-9)
        throw Error("--up must not be parallel to the view direction");
    return cam;
}

void applyLight(const CameraFlags& f, Scene& scene) {
    if (f.light.empty()) return;
    scene.light = parseVec3("--light", f.light);  // world coordinates
    scene.hasLight = true;
    scene.lights.clear();  // the one point light replaces a scene file's "lights"
    scene.lightFollowsCamera = false;
}

}  // namespace gt::app
