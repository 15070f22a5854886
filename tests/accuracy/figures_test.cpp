// The accuracy figures the window shows: read from a report document, one line per setting with
// its measured error (and what it was counted over) and its time against the default.
#include <gtest/gtest.h>

#include "accuracy_figures.h"
#include "accel/adaptive_grid.h"
#include "accel/uniform_grid.h"
#include "util/error.h"

namespace gt::app {
namespace {

using nlohmann::json;

// A report of one accuracy knob with two points, as `gridtrace accuracy` writes it.
json report() {
    json pointA = {{"key", "robust"}, {"value", "robust"}, {"default", true}, {"time_ms_median", 10.0},
                   {"error", {{"metric", "acne + leaks"}, {"value", 0.0}}},
                   {"cases", json::array({{{"pixels_counted", 1000}}, {{"pixels_counted", 500}}})}};
    json pointB = {{"key", "none"}, {"value", "none (the hit point)"}, {"default", false}, {"time_ms_median", 9.0},
                   {"error", {{"metric", "acne + leaks"}, {"value", 1200.0}}},
                   {"cases", json::array({{{"pixels_counted", 1000}}, {{"pixels_counted", 500}}})}};
    json speed = {{"key", "4"}, {"value", "lambda 4"}, {"default", true}, {"time_ms_median", 20.0}};
    json speed8 = {{"key", "8"}, {"value", "lambda 8"}, {"default", false}, {"time_ms_median", 25.0}};
    return {{"format", "gridtrace-accuracy/1"},
            {"device", "test device"},
            {"suite", "quick"},
            {"date", "2026-12-17 00:00 UTC"},
            {"knobs",
             {{"shadow-offset",
               {{"kind", "accuracy"},
                {"metric", {{"name", "acne + leaks"}, {"unit", "pixels"}}},
                {"point_index", {{"robust", 0}, {"none", 1}}},
                {"points", json::array({pointA, pointB})}}},
              {"lambda", {{"kind", "speed"}, {"point_index", {{"4", 0}, {"8", 1}}}, {"points", json::array({speed, speed8})}}}}}};
}

TEST(AccuracyFigures, LineGivesErrorCountedOverAndTimeAgainstTheDefault) {
    const AccuracyFigures f = AccuracyFigures::fromJson(report(), "test");
    EXPECT_EQ(f.origin(), "test device, quick suite, 2026-12-17 00:00 UTC");
    EXPECT_EQ(*f.line("shadow-offset", "none"), "none (the hit point): 1,200 acne + leaks of 1,500 pixels (80 %); time -10 % against robust");
    EXPECT_EQ(*f.line("shadow-offset", "robust"), "robust: 0 acne + leaks of 1,500 pixels; the default");
    EXPECT_EQ(*f.line("lambda", "8"), "lambda 8: time +25 % against lambda 4");
    EXPECT_EQ(*f.line("shadow-offset", "robust", "none"), "robust: 0 acne + leaks of 1,500 pixels; time +11 % against none (the hit point)");
    EXPECT_FALSE(f.line("shadow-offset", "fixed:1e-4"));
    EXPECT_FALSE(f.line("no-such-knob", "robust"));
}

TEST(AccuracyFigures, RejectsWhatIsNotAReport) {
    EXPECT_THROW(AccuracyFigures::fromJson(json{{"format", "other"}}, "x.json"), Error);
    EXPECT_THROW(AccuracyFigures::fromJson(json::array(), "x.json"), Error);
    EXPECT_THROW(AccuracyFigures::fromJson(json{{"format", 1}}, "x.json"), Error);
    // A damaged point (its value a number, its time a string) is refused up front, naming the file.
    json bad = report();
    bad["knobs"]["shadow-offset"]["points"][1]["value"] = 3;
    bad["knobs"]["shadow-offset"]["points"][1]["time_ms_median"] = "fast";
    try {
        AccuracyFigures::fromJson(bad, "x.json");
        ADD_FAILURE() << "a damaged report was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("x.json: not a gridtrace accuracy report"), std::string::npos) << e.what();
    }
}

TEST(AccuracyFigures, BuiltInReportsHaveTheWindowsKnobs) {
    // The committed reports (docs/accuracy) carry the points the panel asks for.
    const AccuracyFigures f = AccuracyFigures::embedded("llvmpipe", true);
    ASSERT_FALSE(f.empty());
    for (const char* key : {"robust", "none", "fixed:1e-4"}) EXPECT_TRUE(f.line("shadow-offset", key)) << key;
    EXPECT_TRUE(f.line("triangle-test", "watertight"));
    EXPECT_TRUE(f.line("triangle-test", "baseline-mt", "baseline-watertight"));
    EXPECT_TRUE(f.line("enlargement-uniform", enlargementKey(GridBuildOptions{}.cellEnlargement, GridBuildOptions{}.enlargementUlps)));
    EXPECT_TRUE(f.line("enlargement-adaptive", enlargementKey(AdaptiveBuildOptions{}.cellEnlargement, AdaptiveBuildOptions{}.enlargementUlps)));
    for (const char* knob : {"spp", "light-samples", "max-depth"}) EXPECT_TRUE(f.has(knob, knob == std::string("spp") ? "1" : knob == std::string("light-samples") ? "16" : "5")) << knob;
}

TEST(AccuracyFigures, FixedOffsetKeysAsTheSweepNamesThem) {
    EXPECT_EQ(fixedOffsetKey(1e-4), "fixed:1e-4");
    EXPECT_EQ(fixedOffsetKey(1e-2f), "fixed:1e-2");
    EXPECT_EQ(fixedOffsetKey(3e-4), "fixed:0.0003");
    EXPECT_EQ(enlargementKey(1e-4, 4.0), "0.0001+4ulps");
    EXPECT_EQ(enlargementKey(0.0, 0.0), "0+0ulps");
}

}  // namespace
}  // namespace gt::app
