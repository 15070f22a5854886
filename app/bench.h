#pragma once
// `gridtrace bench`: a benchmark matrix measured with GPU timestamps.
#include <string>

#include "trace_flags.h"

namespace CLI {
class App;
}

namespace gt::app {

struct BenchArgs {
    std::string suite = "lavapipe";  // lavapipe (512² cases) | gpu (adds 1920x1080 / 4K cases)
    std::string cases;               // cases file ('' = the built-in assets/bench/cases.json)
    std::string assets = "../shared/assets";
    std::string json;                // results file ('' = none)
    std::string device;
    std::string only;                // run only cases whose scene contains this
    std::string view;                // ... and whose view label is this ('' = any)
    std::string res;                 // ... and whose image size is this, WxH ('' = any)
    int frames = 7;
    bool noVariants = false;         // only default and primary-default
    bool traceOnly = false;          // each variant also timed trace-only (camera rays, no shading)
    std::string variantList;         // comma-separated variant names to run ('' = all)
    TraceFlags build;                // grid build parameters of the base configuration
    // --suite effects: the scene that calls for every effect, and the one that calls for none.
    std::string effectsScene = "assets/scenes/cornell-effects.json";
    std::string plainScene = "cornell:point";
};
void addBenchFlags(CLI::App* app, BenchArgs& a);
int runBench(const BenchArgs& args);
// --suite effects (app/bench_effects.cpp).
int runEffectsBench(const BenchArgs& args);

}  // namespace gt::app
