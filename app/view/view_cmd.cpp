#include "view/view_cmd.h"

#include <cstdio>
#include <filesystem>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "cli_util.h"
#include "util/error.h"
#include "view/camera_path.h"
#include "view/viewer.h"
#include "view/window.h"

namespace gt::app {

void addViewFlags(CLI::App* app, ViewArgs& a) {
    addSceneFlag(app, a.scene);
    app->add_option("--res", a.res, "initial window size WIDTHxHEIGHT (the traced image follows the framebuffer)")
        ->capture_default_str();
    app->add_option("--scale", a.scale, "traced pixels per framebuffer pixel, per axis, [0.25, 2]")
        ->check(numberIn(0.25, 2.0, false, false))
        ->capture_default_str();
    app->add_option("--target-ms", a.targetMs,
                    "while the camera moves, lower the traced resolution in steps to hold the GPU frame time near this "
                    "(0 = never)")
        ->check(numberIn(0.0, 10000.0, false, false))
        ->capture_default_str();
    app->add_option("--vsync", a.vsync, "on: FIFO presentation; off: mailbox or immediate where offered")
        ->check(CLI::IsMember({"on", "off"}))
        ->capture_default_str();
    app->add_option("--accumulate", a.accumulate,
                    "on: while the view rests, average its frames where they draw random samples (soft shadows, "
                    "--spp), so the image converges; off: every frame stands alone")
        ->check(CLI::IsMember({"on", "off"}))
        ->capture_default_str();
    app->add_option("--show", a.show,
                    "what a pixel shows: shaded | normals | depth | cells (heat map of cells/voxels visited) | tris "
                    "(heat map of triangles tested)")
        ->check(CLI::IsMember({"shaded", "normals", "depth", "cells", "tris"}))
        ->capture_default_str();
    app->add_option("--camera-path", a.cameraPath, "fly a recorded camera path (one frame per line, docs/view.md), then exit");
    app->add_option("--path-dir", a.pathDir, "folder for the camera paths P records (default: the screenshot folder)");
    app->add_option("--frames", a.frames, "render this many frames, print the summary line and exit (0: until closed)")
        ->check(CLI::Range(0, 100000000))
        ->capture_default_str();
    app->add_option("--screenshot", a.screenshot, "at exit, write the last frame's traced image (no UI) to this PNG");
    app->add_option("--screenshot-dir", a.screenshotDir, "folder for F12 / Shift+F12 screenshots (default: the working folder)");
    app->add_option("--accuracy-report", a.accuracyReport,
                    "accuracy.json of `gridtrace accuracy` whose figures the panel shows for the settings in force "
                    "(default: the built-in report measured on this kind of device)");
    addDeviceFlags(app, a.device, a.validation);
    addCameraFlags(app, a.camera);
    addBuildFlags(app, a.trace);
    addTraceFlags(app, a.trace);
}

namespace {

void checkFolder(const std::string& flag, const std::string& dir) {
    if (dir.empty()) return;
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) throw Error(flag + " " + dir + ": not a folder");
    if (::access(dir.c_str(), W_OK) != 0) throw Error(flag + " " + dir + ": folder is not writable");
}

}  // namespace

int runView(const ViewArgs& a) {
    // Every flag is checked before any work (scene load, window, Vulkan).
    uint32_t width, height;
    parseSize("--res", a.res, width, height);
    checkCameraFlags(a.camera);
    checkTraceFlags(a.trace);
    if (a.trace.baseline)
        throw Error("--baseline is the benchmark's yardstick kernel (uniform grid, primary rays only); "
                    "use `gridtrace render --baseline`");
    checkOutputPath("--screenshot", a.screenshot);
    checkFolder("--screenshot-dir", a.screenshotDir);
    checkFolder("--path-dir", a.pathDir);
    std::vector<PathFrame> path;
    if (!a.cameraPath.empty()) path = loadCameraPath(a.cameraPath);
    AccuracyFigures report;
    if (!a.accuracyReport.empty()) report = AccuracyFigures::load(a.accuracyReport);
    // No display: say so before loading anything (the window could not open anyway).
    if (const std::string why = Window::noDisplayReason(); !why.empty())
        throw Error(why + ": the window needs a display; `gridtrace render` renders headless to a PNG");

    std::optional<Camera> fileCamera;
    Scene scene = loadScene(a.scene, &fileCamera);
    applyLight(a.camera, scene);
    Viewer viewer(a, std::move(scene), fileCamera, std::move(path), std::move(report));
    return viewer.run();
}

}  // namespace gt::app
