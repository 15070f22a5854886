#pragma once
// `gridtrace render`: one headless frame -> PNG, hit dumps, GPU frame time, a summary line.
#include <string>

#include "scene_args.h"
#include "trace_flags.h"

namespace CLI {
class App;
}

namespace gt::app {

struct RenderArgs {
    std::string scene = "cornell";
    std::string res = "512x512";
    std::string out = "gridtrace.png";
    std::string dumpHits;
    int frames = 5;
    bool stats = false;
    std::string device;
    bool validation = false;
    CameraFlags camera;
    TraceFlags trace;
};
void addRenderFlags(CLI::App* app, RenderArgs& a);
int runRender(const RenderArgs& a);

}  // namespace gt::app
