#pragma once
// The live window's loop: input and the fly camera, both grids, the renderer recording into
// the presenter's frames, the blit to the swapchain, the UI panel on top, screenshots, camera
// paths, and the resolution governor. One object, members in creation order (torn down in
// reverse, after the device is idle).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "render/gpu_scene.h"
#include "render/renderer.h"
#include "scene/camera.h"
#include "scene/scene.h"
#include "trace_flags.h"
#include "view/accumulation.h"
#include "view/camera_path.h"
#include "view/fly_camera.h"
#include "view/frame_stats.h"
#include "view/grid_set.h"
#include "view/overlay.h"
#include "view/presenter.h"
#include "view/resolution_governor.h"
#include "view/view_cmd.h"
#include "view/window.h"
#include "accuracy_figures.h"
#include "vk/context.h"

namespace gt::app {

class Viewer {
public:
    // Light samples per hit and frame while frames accumulate, unless --light-samples says.
    static constexpr uint32_t kWindowLightSamples = 4;
    // `report`: the accuracy figures the panel shows (empty: the built-in report for the device).
    Viewer(const ViewArgs& args, Scene scene, const std::optional<Camera>& fileCamera, std::vector<PathFrame> path,
           AccuracyFigures report);
    int run();

private:
    struct IdleOnExit {
        const vk::Context& ctx;
        ~IdleOnExit() { vkDeviceWaitIdle(ctx.device()); }
    };

    // One frame of the loop, and what it is made of.
    void frame();
    bool handleKeys();
    bool moveCamera(double dt);  // true when the view changed
    bool interacting_ = false;   // set by moveCamera: keys, wheel, or the mouse over the panel
    void collect(uint32_t slot);
    void drawPanel();
    void panelTiming();
    void panelGrids();
    void panelTracing();
    void panelAccuracy();
    void panelResolution();
    void panelViews();
    void applyOptions();
    void recreateSwapchain();
    VkExtent2D capacity() const;
    VkExtent2D tracedExtent(int step) const;
    void recordComposite(const Presenter::Frame& f, VkExtent2D traced, VkBuffer windowShot);
    void switchGrid(GridKind kind);
    void writeTracedScreenshot(const std::string& path);
    void writeWindowScreenshot(const std::string& path, const vk::Buffer& pixels);
    void toggleRecording();
    void updateTitle(double now);
    std::string summary() const;
    Camera currentCamera() const;

    const ViewArgs& args_;
    Scene scene_;
    Camera startCamera_;
    std::vector<PathFrame> path_;
    Window window_;
    vk::Context ctx_;
    vk::UniqueSurface surface_;
    TraceConfig cfg_;
    GpuScene gpuScene_;
    GridSet grids_;
    GridKind shown_;
    std::unique_ptr<Renderer> renderer_;
    Presenter presenter_;
    Overlay overlay_;
    IdleOnExit idle_;

    // Camera, resolution, timing.
    FlyCamera fly_;
    ResolutionGovernor governor_;
    FrameStats stats_;
    TraceOptions options_;      // what the UI edits; the renderer's prepare() gets it each frame
    bool accumulate_ = true;    // average the frames of a resting view where the frame is sampled
    Accumulation accumulation_;
    VkExtent2D lastRecorded_{0, 0};  // what the last recorded frame traced
    AccuracyFigures figures_;   // what the accuracy report measured for the settings in force
    float scale_ = 1.0f, uiScale_ = 1.0f;  // uiScale_: the slider's value, applied when released
    double lastTime_ = 0, lastTitle_ = -1;
    bool mouseLook_ = false;
    double lastX_ = 0, lastY_ = 0;
    bool slotPending_[Presenter::kFramesInFlight] = {};
    int slotStep_[Presenter::kFramesInFlight] = {};
    uint64_t submitted_ = 0;
    size_t pathIndex_ = 0;
    bool rebuildSwapchain_ = false;
    // UI and requests.
    bool uiVisible_ = true;
    bool pendingSwitch_ = false;
    bool tracedShot_ = false, windowShot_ = false;
    bool recording_ = false;
    std::vector<PathFrame> recorded_;
    double recordStart_ = 0;
    uint32_t loopLimited_ = 0;
    VkExtent2D lastExtent_{0, 0};  // what the last measured frame traced
    std::string message_;  // the last event worth showing in the panel
};

}  // namespace gt::app
