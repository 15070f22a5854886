// gridtrace CLI: `view` (the live window; also what `gridtrace` alone opens), `render` (one
// headless frame -> PNG, hit dumps, GPU frame time), `bench` (the benchmark matrix), `accuracy`
// (what accuracy costs in time), `devices` (the Vulkan devices). Each command's flags and work
// live in its own file; this one only wires them up and turns errors into one line and an exit
// code.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "accuracy.h"
#include "bench.h"
#include "cli_util.h"
#include "render_cmd.h"
#include "util/error.h"
#include "view/view_cmd.h"
#include "vk/context.h"

int main(int argc, char** argv) {
    using namespace gt::app;
    CLI::App app{"gridtrace: a Vulkan compute ray tracer over uniform and adaptive grids (3DDDA)"};
    app.require_subcommand(0, 1);
    ViewArgs va;
    CLI::App* view = app.add_subcommand("view", "the live window: fly through the scene, switch grids, see what each costs "
                                                "(the default command; needs a display)");
    addViewFlags(view, va);
    RenderArgs ra;
    CLI::App* render = app.add_subcommand("render", "render one frame headless, write a PNG, print the GPU frame time");
    addRenderFlags(render, ra);
    BenchArgs ba;
    CLI::App* bench = app.add_subcommand("bench", "benchmark matrix (GPU timestamps): scenes x configurations");
    addBenchFlags(bench, ba);
    AccuracyArgs aa;
    CLI::App* accuracy = app.add_subcommand(
        "accuracy", "sweep the knobs that trade accuracy for time: GPU time and measured error per value");
    addAccuracyFlags(accuracy, aa);
    CLI::App* devices = app.add_subcommand("devices", "list Vulkan devices");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    noteGiven(render, ra.camera);
    noteGiven(view, va.camera);
    try {
        if (*devices) {
            for (const gt::vk::DeviceInfo& d : gt::vk::Context::listDevices())
                std::printf("%u: %s (Vulkan %u.%u)\n", d.index, d.name.c_str(), VK_API_VERSION_MAJOR(d.apiVersion),
                            VK_API_VERSION_MINOR(d.apiVersion));
            return 0;
        }
        if (*accuracy) return runAccuracy(aa);
        if (*bench) {
            checkOutputPath("--json", ba.json);
            return runBench(ba);
        }
        if (*render) return runRender(ra);
        return runView(va);  // `view` is also the default command
    } catch (const gt::Error& e) {
        std::fprintf(stderr, "gridtrace: error: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "gridtrace: internal error: %s\n", e.what());
        return 2;
    }
}
