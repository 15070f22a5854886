// The window's parts that need no window: the fly camera, camera paths, frame statistics, the
// resolution governor, output names and frame accumulation.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "util/error.h"
#include "view/accumulation.h"
#include "view/camera_path.h"
#include "view/fly_camera.h"
#include "view/frame_stats.h"
#include "view/output_names.h"
#include "view/resolution_governor.h"

namespace gt::app {
namespace {

Camera testCamera() {
    Camera c;
    c.eye = {0, 1, 5};
    c.target = {0, 1, 0};
    c.up = {0, 1, 0};
    c.fovDeg = 40;
    return c;
}

TEST(FlyCamera, StartsAtTheGivenCameraAndResets) {
    FlyCamera fly(testCamera(), 3.0);
    Camera c = fly.camera();
    EXPECT_EQ(c.eye, testCamera().eye);
    EXPECT_EQ(c.target, testCamera().target);
    EXPECT_DOUBLE_EQ(c.fovDeg, 40.0);
    FlyInput in;
    in.forward = 1;
    in.look = {30, -10};
    EXPECT_TRUE(fly.update(in, 0.5));
    EXPECT_NE(fly.camera().eye, testCamera().eye);
    fly.reset();
    EXPECT_EQ(fly.camera().eye, testCamera().eye);
    EXPECT_EQ(fly.camera().target, testCamera().target);
}

TEST(FlyCamera, MotionDependsOnTimeNotFrames) {
    FlyInput in;
    in.forward = 1;
    in.strafe = 1;
    FlyCamera a(testCamera(), 3.0), b(testCamera(), 3.0);
    a.update(in, 0.5);
    for (int i = 0; i < 50; ++i) b.update(in, 0.01);
    EXPECT_NEAR(glm::length(a.camera().eye - b.camera().eye), 0.0, 1e-12);
    // A third of the scene size per second, Shift x4.
    FlyCamera c(testCamera(), 3.0);
    FlyInput fwd;
    fwd.forward = 1;
    c.update(fwd, 1.0);
    EXPECT_NEAR(glm::length(c.camera().eye - testCamera().eye), 1.0, 1e-12);
    fwd.fast = true;
    c.update(fwd, 1.0);
    EXPECT_NEAR(glm::length(c.camera().eye - testCamera().eye), 5.0, 1e-12);
}

TEST(FlyCamera, ScrollChangesSpeedAndPitchStopsShortOfThePoles) {
    FlyCamera fly(testCamera(), 3.0);
    const double s0 = fly.speed();
    FlyInput in;
    in.scroll = 2;
    EXPECT_FALSE(fly.update(in, 0.1));  // speed only: the view did not change
    EXPECT_NEAR(fly.speed(), s0 * FlyCamera::kScrollFactor * FlyCamera::kScrollFactor, 1e-12);
    FlyInput up;
    up.look = {0, -100000};
    fly.update(up, 0.1);
    const Camera c = fly.camera();
    const glm::dvec3 f = glm::normalize(c.target - c.eye);
    EXPECT_GT(glm::length(glm::cross(f, c.up)), std::sin(glm::radians(0.9)));
}

TEST(FlyCamera, PrintsRenderFlagsAtFullPrecision) {
    Camera c = testCamera();
    c.eye.x = 0.1;
    const std::string s = cameraFlags(c);
    EXPECT_NE(s.find("--eye 0.10000000000000001,1,5 --target 0,1,0 --up 0,1,0 --fov 40"), std::string::npos) << s;
}

TEST(CameraPath, RoundTripsAtFullPrecision) {
    std::vector<PathFrame> frames(2);
    frames[0].camera = testCamera();
    frames[1].t = 0.25;
    frames[1].camera = testCamera();
    frames[1].camera.eye = {0.1, 1.0 / 3.0, 7};
    const std::vector<PathFrame> back = parseCameraPath(formatCameraPath(frames), "p.txt");
    ASSERT_EQ(back.size(), 2u);
    EXPECT_EQ(back[1].camera.eye, frames[1].camera.eye);
    EXPECT_EQ(back[1].camera.target, frames[1].camera.target);
    EXPECT_DOUBLE_EQ(back[1].t, 0.25);
}

TEST(CameraPath, ErrorsNameFileAndLine) {
    auto message = [](const std::string& text) {
        try {
            parseCameraPath(text, "path.txt");
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    const std::string good = "0 0 1 5 0 1 0 0 1 0 45\n";
    EXPECT_EQ(message("# comment\n\n" + good + "0 1 2\n"), "path.txt:4: expected 11 numbers (t eye.xyz target.xyz up.xyz fov), got 3");
    EXPECT_EQ(message(good + "0 0 1 5 0 1 x 0 1 0 45\n"), "path.txt:2: 'x' is not a number");
    EXPECT_EQ(message("0 0 1 5 0 1 0 0 1 0 nan\n"), "path.txt:1: 'nan' is not a finite number");
    EXPECT_EQ(message("0 0 1 5 0 1 0 0 1 0 180\n"), "path.txt:1: fov must be in (0, 180), got 180");
    EXPECT_EQ(message("0 0 1 0 0 1 0 0 1 0 45\n"), "path.txt:1: eye and target must differ");
    EXPECT_EQ(message("0 0 1 5 0 1 0 0 0 1 45\n"), "path.txt:1: up must not be zero or along the view direction");
    EXPECT_EQ(message("# nothing\n"), "path.txt: no frames (one line per frame: t eye.xyz target.xyz up.xyz fov)");
    EXPECT_EQ(message(good), "accepted");
}

TEST(FrameStats, MedianAndP95AsRenderReportsThem) {
    const Percentiles p = percentiles({5, 1, 4, 2, 3});
    EXPECT_EQ(p.median, 3);
    EXPECT_EQ(p.p95, 5);
    FrameStats s;
    for (int i = 1; i <= 200; ++i) s.add(i, 1000);
    EXPECT_EQ(s.plot().size(), FrameStats::kWindow);
    EXPECT_EQ(s.recent().median, 141);  // the last 120: 81..200
    EXPECT_EQ(s.overall().median, 101);
    EXPECT_EQ(s.count(), 200u);
    EXPECT_DOUBLE_EQ(s.lastMrays(), 1000.0 / (200 * 1e3));
}

TEST(ResolutionGovernor, DropsWhileMovingAndReturnsAtRest) {
    ResolutionGovernor g(33.0);
    double t = 0;
    EXPECT_EQ(g.update(true, t), 0);
    g.measured(0, 200.0);  // full resolution is far too slow
    const int step = g.update(true, t += 0.016);
    EXPECT_GT(step, 0);
    EXPECT_GE(ResolutionGovernor::kScale[step] / 1.0, 0.125);
    // Predicted from pixels: 200 * s^2 <= 0.9 * 33.
    const double s = ResolutionGovernor::kScale[step];
    EXPECT_LE(200.0 * s * s, 0.9 * 33.0);
    EXPECT_GT(200.0 * ResolutionGovernor::kScale[step - 1] * ResolutionGovernor::kScale[step - 1], 0.9 * 33.0);
    // A stale time from the old step changes nothing; a fast one at this step steps up one.
    g.measured(0, 500.0);
    EXPECT_EQ(g.update(true, t += 0.016), step);
    g.measured(step, 1.0);
    EXPECT_EQ(g.update(true, t += 0.016), step - 1);
    // At rest: full resolution.
    EXPECT_EQ(g.update(false, t + ResolutionGovernor::kRestSeconds + 0.01), 0);
    // The steps reach at least a quarter per axis.
    EXPECT_LE(ResolutionGovernor::kScale[ResolutionGovernor::kSteps - 1], 0.25f);
}

TEST(ResolutionGovernor, OffWithoutATarget) {
    ResolutionGovernor g(0.0);
    g.measured(0, 1000.0);
    EXPECT_EQ(g.update(true, 0.0), 0);
}

TEST(OutputNames, TimestampedWithACounterWhenTaken) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("gt-names-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string a = timestampedPath(dir.string(), "gridtrace", ".png");
    EXPECT_EQ(fs::path(a).parent_path(), dir);
    const std::string name = fs::path(a).filename().string();
    ASSERT_EQ(name.size(), std::string("gridtrace-YYYYmmdd-HHMMSS.png").size()) << name;
    EXPECT_EQ(name.substr(0, 10), "gridtrace-");
    std::ofstream(a) << "x";
    const std::string b = timestampedPath(dir.string(), "gridtrace", ".png");
    if (fs::path(b).filename().string().substr(0, 25) == name.substr(0, 25)) {
        EXPECT_EQ(b, a.substr(0, a.size() - 4) + "-2.png");  // the same second: a counter
    }
    fs::remove_all(dir);
}

// Frames of an unchanged view join the mean; a change of camera, options or traced size, or a
// restart, begins it again; without accumulation every frame stands alone.
TEST(Accumulation, CountsFramesOfAnUnchangedViewAndRestartsOnAnyChange) {
    Accumulation a;
    TraceOptions o;
    o.accumulate = true;
    const Camera cam = testCamera();
    const VkExtent2D full{64, 48};
    EXPECT_EQ(a.frames(), 0u);
    EXPECT_EQ(a.next(cam, o, full), 0u);
    EXPECT_EQ(a.next(cam, o, full), 1u);
    EXPECT_EQ(a.next(cam, o, full), 2u);
    EXPECT_EQ(a.frames(), 3u);

    Camera moved = cam;
    moved.eye.x += 1e-9;
    EXPECT_EQ(a.next(moved, o, full), 0u);
    EXPECT_EQ(a.next(moved, o, full), 1u);
    EXPECT_EQ(a.next(moved, o, {32, 24}), 0u);  // the governor's lower resolution
    EXPECT_EQ(a.next(moved, o, full), 0u);
    TraceOptions other = o;
    other.lightSamples = 4;
    EXPECT_EQ(a.next(moved, other, full), 0u);
    EXPECT_EQ(a.next(moved, other, full), 1u);
    a.restart();
    EXPECT_EQ(a.next(moved, other, full), 0u);
    EXPECT_EQ(a.frames(), 1u);

    TraceOptions off = other;
    off.accumulate = false;
    EXPECT_EQ(a.next(moved, off, full), 0u);
    EXPECT_EQ(a.next(moved, off, full), 0u);
    EXPECT_EQ(a.frames(), 0u);
}

}  // namespace
}  // namespace gt::app
