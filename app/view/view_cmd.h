#pragma once
// `gridtrace view` (also `gridtrace` with no command): the live window. Flags: those of
// `render` for the scene, camera, grids and tracing (the same registration and resolution,
// app/scene_args.h and app/trace_flags.h), and the window's own.
#include <string>

#include "scene_args.h"
#include "trace_flags.h"

namespace CLI {
class App;
}

namespace gt::app {

struct ViewArgs {
    std::string scene = "cornell";
    std::string res = "1280x720";  // the window's initial size
    std::string device;
    bool validation = false;
    std::string vsync = "on";
    std::string accumulate = "on"; // average the frames of a resting view where they draw random samples
    std::string show = "shaded";   // what a pixel shows: shaded | normals | depth | cells | tris
    double targetMs = 33.0;        // while moving, hold the GPU frame time near this (0 = off)
    double scale = 1.0;            // traced pixels per framebuffer pixel, per axis
    std::string cameraPath;        // fly this recorded path, then exit
    std::string pathDir;           // where P writes recorded paths ('' = the screenshot folder)
    int frames = 0;                // render this many frames, print the summary, exit (0 = until closed)
    std::string screenshot;        // at exit, the last frame's traced image
    std::string screenshotDir;     // where F12 / Shift+F12 write ('' = the working folder)
    std::string accuracyReport;    // accuracy.json the panel's figures come from ('' = the built-in one)
    CameraFlags camera;
    TraceFlags trace;
};
void addViewFlags(CLI::App* app, ViewArgs& a);
int runView(const ViewArgs& a);

}  // namespace gt::app
