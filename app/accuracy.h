#pragma once
// `gridtrace accuracy`: what accuracy costs in time. Each knob that trades accuracy for time is
// swept over its values on hard cases and ordinary scenes; for every point the GPU frame time
// (median and p95 of timed frames, timestamps) and the error against the double-precision
// reference are measured. Speed-only knobs get time and grid bytes. Results: DIR/accuracy.json,
// DIR/accuracy.md and plots DIR/*.png (app/accuracy_plot.py, where python3 with matplotlib exists).
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vk/context.h"

namespace CLI {
class App;
}

namespace gt::app {

struct AccuracyArgs {
    std::string suite = "quick";  // quick | full (| tiny: two knobs, two values, 64x64; for the tests)
    std::string out;              // output folder (created if missing)
    std::string device;
    std::string knobs;            // comma-separated subset of the suite's knobs ('' = all)
    bool validation = false;
    bool noPlots = false;
};
void addAccuracyFlags(CLI::App* app, AccuracyArgs& a);
int runAccuracy(const AccuracyArgs& a);

// The knobs each suite sweeps, in order.
std::vector<std::string> accuracyKnobs(const std::string& suite);

// The sweep: every knob of the suite (or of `knobs`, comma-separated) on this device; one
// progress line per measured point. Returns the document written as accuracy.json: knobs by
// name ("knobs"), in order ("knob_order"); each knob's points in order ("points") and by value
// key ("point_index": key -> position), so a reader can find a setting's measured error and time.
using AccuracyProgress = std::function<void(const std::string& line)>;
nlohmann::json runAccuracySweep(const vk::Context& ctx, const std::string& suite, const std::string& knobs,
                                const AccuracyProgress& progress);
// The Markdown report of a sweep document (accuracy.md).
std::string accuracyMarkdown(const nlohmann::json& doc);

}  // namespace gt::app
