#include "view/viewer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "cli_util.h"
#include "util/error.h"
#include "util/io.h"
#include "view/output_names.h"
#include "vk/check.h"

namespace gt::app {

namespace {

double now() {
    using namespace std::chrono;
    return duration<double>(steady_clock::now().time_since_epoch()).count();
}

uint32_t windowSize(const std::string& res, bool width) {
    uint32_t w, h;
    parseSize("--res", res, w, h);
    return width ? w : h;
}

// The device that draws into the window: one whose queue can also present to it.
vk::ContextOptions contextOptions(const ViewArgs& a, const Window& w) {
    vk::ContextOptions o;
    o.validation = a.validation;
    o.device = a.device;
    o.instanceExtensions = w.instanceExtensions();
    o.deviceExtensions = {VK_KHR_SWAPCHAIN_EXTENSION_NAME};
    o.presentSupport = &Window::presentationSupport;
    return o;
}

std::string sceneLabel(const Scene& s) {
    const std::string name = std::filesystem::path(s.name).filename().string();
    return name.empty() ? s.name : name;
}

}  // namespace

Viewer::Viewer(const ViewArgs& args, Scene scene, const std::optional<Camera>& fileCamera, std::vector<PathFrame> path,
               AccuracyFigures report)
    : args_(args),
      scene_(std::move(scene)),
      startCamera_(resolveCamera(args.camera, scene_, fileCamera, windowSize(args.res, true), windowSize(args.res, false))),
      path_(std::move(path)),
      window_(windowSize(args.res, true), windowSize(args.res, false), "gridtrace | " + sceneLabel(scene_)),
      ctx_(contextOptions(args, window_)),
      surface_(window_.createSurface(ctx_.instance())),
      cfg_(resolveConfig(args.trace, ctx_, scene_,
                         std::max(1u, uint32_t(std::lround(window_.framebufferSize().width * args.scale))),
                         std::max(1u, uint32_t(std::lround(window_.framebufferSize().height * args.scale))))),
      gpuScene_(ctx_, scene_),
      grids_(ctx_, scene_, gpuScene_, {cfg_.uniform, cfg_.adaptive}),
      shown_(cfg_.grid),
      renderer_([this] {
          // The grid the window opens on is built here; the other one on a worker meanwhile.
          grids_.buildNow(shown_);
          return std::make_unique<Renderer>(ctx_, gpuScene_, *grids_.gpu(shown_));
      }()),
      presenter_(ctx_, surface_.get(), window_.framebufferSize(), args.vsync == "on"),
      overlay_(ctx_, window_.handle(), presenter_.renderPass(), presenter_.imageCount()),
      idle_{ctx_},
      fly_(startCamera_, glm::length(glm::dvec3(scene_.bounds().hi - scene_.bounds().lo))),
      governor_(args.targetMs),
      options_(cfg_.trace),
      figures_(report.empty() ? AccuracyFigures::embedded(ctx_.deviceName(), ctx_.isCpu()) : std::move(report)),
      scale_(float(args.scale)),
      uiScale_(float(args.scale)) {
    grids_.startBuild(shown_ == GridKind::Uniform ? GridKind::Adaptive : GridKind::Uniform);
    const char* views[gpu::kViewCount] = {"shaded", "normals", "depth", "cells", "tris"};
    for (uint32_t v = 0; v < gpu::kViewCount; ++v)
        if (args.show == views[v]) options_.debugView = v;
    accumulate_ = args.accumulate == "on";
    // Accumulating, a frame needs fewer light samples: kWindowLightSamples a frame reach the
    // headless default's count after a few frames at rest, and keep a moving view 4x lighter.
    if (accumulate_ && options_.lightSamples == 0) options_.lightSamples = kWindowLightSamples;
    applyOptions();
}

Camera Viewer::currentCamera() const {
    if (!path_.empty()) return path_[std::min(pathIndex_, path_.size() - 1)].camera;
    return fly_.camera();
}

VkExtent2D Viewer::capacity() const {
    const VkExtent2D e = presenter_.extent();
    return {std::max(1u, uint32_t(std::lround(e.width * scale_))), std::max(1u, uint32_t(std::lround(e.height * scale_)))};
}

VkExtent2D Viewer::tracedExtent(int step) const {
    const VkExtent2D c = capacity();
    const float s = ResolutionGovernor::kScale[step];
    return {std::max(1u, uint32_t(std::lround(c.width * s))), std::max(1u, uint32_t(std::lround(c.height * s)))};
}

void Viewer::applyOptions() {
    const VkExtent2D c = capacity();
    options_.width = c.width;
    options_.height = c.height;
    renderer_->prepare(options_);
    // Accumulation where a frame draws random samples (soft shadows, anti-aliasing); a frame
    // without them would average identical images.
    const EffectSet fx = renderer_->effects();
    const bool accumulate = accumulate_ && (fx.softShadows || fx.multiSample);
    if (options_.accumulate != accumulate) {
        options_.accumulate = accumulate;
        renderer_->prepare(options_);
    }
}

void Viewer::recreateSwapchain() {
    presenter_.recreate(window_.framebufferSize());
    rebuildSwapchain_ = false;
    applyOptions();  // the traced image follows the framebuffer
}

void Viewer::switchGrid(GridKind kind) {
    pendingSwitch_ = false;
    if (kind == shown_) return;
    GpuGrid* g = grids_.gpu(kind);
    if (!g) {
        pendingSwitch_ = true;
        message_ = std::string("the ") + gridKindName(kind) + " grid is still building; switching when it is ready";
        return;
    }
    shown_ = kind;
    renderer_->setGrid(*g);
    accumulation_.restart();
    message_ = std::string("showing the ") + gridKindName(kind) + " grid";
    std::printf("grid: %s\n", gridKindName(kind));
    std::fflush(stdout);
}

// Keys pressed since the last frame (held keys are read in moveCamera); true if one changed
// what is traced (a grid switch, a camera reset), so that the resolution governor and the
// accumulation treat it as motion; the panel, screenshots, printing the camera and recording
// leave the image (and a converging accumulation) as it is.
bool Viewer::handleKeys() {
    const std::vector<Window::Key> keys = window_.takeKeyPresses();
    bool changed = false;
    for (const Window::Key& k : keys) {
        if (k.key == GLFW_KEY_ESCAPE) window_.requestClose();
        else if (k.key == GLFW_KEY_F1) uiVisible_ = !uiVisible_;
        else if (k.key == GLFW_KEY_F12) (k.mods & GLFW_MOD_SHIFT ? windowShot_ : tracedShot_) = true;
        else if (overlay_.wantsKeyboard()) continue;  // typing into the panel
        else if (k.key == GLFW_KEY_G) {
            switchGrid(shown_ == GridKind::Uniform ? GridKind::Adaptive : GridKind::Uniform);
            changed = true;
        } else if (k.key == GLFW_KEY_R) {
            fly_.reset();
            changed = true;
        } else if (k.key == GLFW_KEY_C) {
            std::printf("camera: %s\n", cameraFlags(currentCamera()).c_str());
            std::fflush(stdout);
        } else if (k.key == GLFW_KEY_P) toggleRecording();
    }
    return changed;
}

// The fly camera from held keys, the mouse (right button held) and the wheel; true if it moved.
bool Viewer::moveCamera(double dt) {
    FlyInput in;
    const bool keys = !overlay_.wantsKeyboard();
    if (keys) {
        in.forward = int(window_.keyDown(GLFW_KEY_W)) - int(window_.keyDown(GLFW_KEY_S));
        in.strafe = int(window_.keyDown(GLFW_KEY_D)) - int(window_.keyDown(GLFW_KEY_A));
        in.rise = int(window_.keyDown(GLFW_KEY_E)) - int(window_.keyDown(GLFW_KEY_Q));
        in.fast = window_.keyDown(GLFW_KEY_LEFT_SHIFT) || window_.keyDown(GLFW_KEY_RIGHT_SHIFT);
    }
    const double scroll = window_.takeScroll();
    interacting_ = scroll != 0.0;
    if (!overlay_.wantsMouse()) in.scroll = scroll;
    // Mouse look while the right button is held (started outside the panel).
    const bool down = window_.rightButtonDown();
    double x, y;
    window_.cursor(x, y);
    if (down && !mouseLook_ && !overlay_.wantsMouse()) {
        mouseLook_ = true;
        window_.setCursorCaptured(true);
        window_.cursor(x, y);
    } else if (mouseLook_ && down) {
        in.look = {x - lastX_, y - lastY_};
    } else if (mouseLook_ && !down) {
        mouseLook_ = false;
        window_.setCursorCaptured(false);
    }
    if (overlay_.wantsMouse() && (x != lastX_ || y != lastY_)) interacting_ = true;
    lastX_ = x;
    lastY_ = y;
    if (!path_.empty()) return false;  // a replay flies the recorded cameras
    return fly_.update(in, dt);
}

// A frame slot's results, once its fence has signalled: GPU time into the statistics and the
// resolution governor.
void Viewer::collect(uint32_t slot) {
    if (!slotPending_[slot]) return;
    slotPending_[slot] = false;
    const Renderer::FrameResult r = renderer_->collect(slot);
    stats_.add(r.gpuMs, uint64_t(r.extent.width) * r.extent.height);
    governor_.measured(slotStep_[slot], r.gpuMs);
    loopLimited_ = r.loopLimited;
    lastExtent_ = r.extent;
    if (r.fellBack) message_ = "llvmpipe's loop limit: the persistent schedule fell back to one workgroup per tile";
}

void Viewer::toggleRecording() {
    recording_ = !recording_;
    if (recording_) {
        recorded_.clear();
        recordStart_ = now();
        message_ = "recording a camera path (P stops)";
        std::printf("recording a camera path\n");
    } else if (!recorded_.empty()) {
        const std::string dir = args_.pathDir.empty() ? args_.screenshotDir : args_.pathDir;
        const std::string file = timestampedPath(dir, "gridtrace-path", ".txt");
        saveCameraPath(file, recorded_);
        message_ = "camera path: " + file;
        std::printf("camera path: %s (%zu frames; replay with --camera-path %s)\n", file.c_str(), recorded_.size(),
                    file.c_str());
    }
    std::fflush(stdout);
}

void Viewer::updateTitle(double t) {
    if (t - lastTitle_ < 0.25) return;
    lastTitle_ = t;
    char buf[256];
    std::snprintf(buf, sizeof buf, "gridtrace | %s | %s grid | %.2f ms GPU", sceneLabel(scene_).c_str(), gridKindName(shown_),
                  stats_.recent().median);
    window_.setTitle(buf);
}

// The frame: trace into the renderer's image, blit it over the swapchain image (scaled when
// the traced size is smaller), draw the UI over it in the render pass, and (Shift+F12) copy the
// result out.
void Viewer::recordComposite(const Presenter::Frame& f, VkExtent2D traced, VkBuffer windowShot) {
    const Camera cam = currentCamera();
    renderer_->record(f.cmd, cam, f.slot, traced, accumulation_.next(cam, renderer_->options(), traced));
    lastRecorded_ = traced;

    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.srcAccessMask = 0;  // after the acquire semaphore, waited at the transfer stage
    b.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    b.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    b.newLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = f.image;
    b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdPipelineBarrier(f.cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0, nullptr,
                         1, &b);
    const VkExtent2D sc = presenter_.extent();
    VkImageBlit blit{};
    blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.srcOffsets[1] = {int32_t(traced.width), int32_t(traced.height), 1};
    blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.dstOffsets[1] = {int32_t(sc.width), int32_t(sc.height), 1};
    const bool same = traced.width == sc.width && traced.height == sc.height;
    vkCmdBlitImage(f.cmd, renderer_->colorImage().get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, f.image,
                   VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, same ? VK_FILTER_NEAREST : VK_FILTER_LINEAR);

    VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    rp.renderPass = presenter_.renderPass();
    rp.framebuffer = f.framebuffer;
    rp.renderArea = {{0, 0}, sc};
    vkCmdBeginRenderPass(f.cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
    overlay_.render(f.cmd, uiVisible_);
    vkCmdEndRenderPass(f.cmd);

    if (windowShot) {
        b.srcAccessMask = 0;  // the render pass's outgoing dependency made the writes available
        b.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
        b.oldLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
        b.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        vkCmdPipelineBarrier(f.cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0,
                             nullptr, 1, &b);
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {sc.width, sc.height, 1};
        vkCmdCopyImageToBuffer(f.cmd, f.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, windowShot, 1, &region);
        b.srcAccessMask = 0;
        b.dstAccessMask = 0;
        b.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        b.newLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
        vkCmdPipelineBarrier(f.cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0, 0, nullptr, 0,
                             nullptr, 1, &b);
        VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        vkCmdPipelineBarrier(f.cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0,
                             nullptr);
    }
}

// F12 and --screenshot: a full-resolution frame of the current camera, without the UI: the
// accumulated image where the view has rested at full resolution, else one frame rendered now.
void Viewer::writeTracedScreenshot(const std::string& path) {
    VK_CHECK(vkDeviceWaitIdle(ctx_.device()));
    const TraceOptions& o = renderer_->options();
    const bool refined = accumulation_.frames() > 1 && lastRecorded_.width == o.width && lastRecorded_.height == o.height;
    if (!refined) {
        renderer_->render(currentCamera());
        accumulation_.restart();  // the mean now holds this one frame
    }
    const std::vector<uint32_t> px = renderer_->readColor();
    writePng(path, px.data(), renderer_->options().width, renderer_->options().height);
}

// Shift+F12: the window as shown, UI included (BGRA swapchains swizzled to RGBA).
void Viewer::writeWindowScreenshot(const std::string& path, const vk::Buffer& pixels) {
    const VkExtent2D e = presenter_.extent();
    std::vector<uint32_t> px(size_t(e.width) * e.height);
    std::memcpy(px.data(), pixels.mapped, px.size() * 4);
    for (uint32_t& p : px) {
        if (presenter_.bgra()) p = (p & 0xFF00FF00u) | ((p & 0xFFu) << 16) | ((p >> 16) & 0xFFu);
        p |= 0xFF000000u;
    }
    writePng(path, px.data(), e.width, e.height);
}

void Viewer::frame() {
    const double t = now();
    const double dt = std::clamp(t - lastTime_, 0.0, 0.25);
    lastTime_ = t;

    // Finished grid builds; the grid shown, if rebuilt, is rebound.
    const unsigned changed = grids_.poll();
    const GridKind other = shown_ == GridKind::Uniform ? GridKind::Adaptive : GridKind::Uniform;
    if (changed & (1u << int(shown_))) {
        renderer_->setGrid(*grids_.gpu(shown_));
        accumulation_.restart();
    }
    if (changed & (1u << int(other))) renderer_->prepareFor(*grids_.gpu(other));  // G then costs nothing
    if (pendingSwitch_ && grids_.gpu(other)) switchGrid(other);

    const bool keys = handleKeys();
    const bool moved = moveCamera(dt);

    // The slot's previous frame is done: its results, then what this frame traces.
    uint32_t slot = 0;
    presenter_.waitSlot(slot);
    collect(slot);
    // Lower resolution while the camera moves or the panel is in use, full when all rests.
    const int step = path_.empty() ? governor_.update(moved || keys || interacting_ || overlay_.active(), t) : 0;

    overlay_.newFrame();
    drawPanel();
    applyOptions();

    vk::Buffer shot;
    const bool windowShot = windowShot_ && presenter_.canReadBack();
    if (windowShot_ && !windowShot) std::fprintf(stderr, "gridtrace: this swapchain's images cannot be copied (Shift+F12)\n");
    windowShot_ = false;
    if (windowShot) {
        const VkExtent2D e = presenter_.extent();
        shot = vk::createBuffer(ctx_, VkDeviceSize(e.width) * e.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                vk::MemoryUse::Readback, "window screenshot");
    }
    Presenter::Frame f;
    if (!presenter_.begin(slot, f)) {
        overlay_.render(VK_NULL_HANDLE, false);  // ends the UI frame
        recreateSwapchain();
        return;
    }
    const VkExtent2D traced = tracedExtent(step);
    recordComposite(f, traced, windowShot ? shot.get() : VK_NULL_HANDLE);
    slotPending_[slot] = true;
    slotStep_[slot] = step;
    if (!presenter_.end(f)) rebuildSwapchain_ = true;
    ++submitted_;
    if (recording_) recorded_.push_back({std::max(0.0, t - recordStart_), fly_.camera()});

    // Screenshots after the frame (the traced one re-renders at full resolution).
    if (windowShot) {
        presenter_.waitFrame(f);
        const std::string file = timestampedPath(args_.screenshotDir, "gridtrace", ".png");
        writeWindowScreenshot(file, shot);
        std::printf("screenshot (window): %s\n", file.c_str());
        std::fflush(stdout);
    }
    if (tracedShot_) {
        tracedShot_ = false;
        const std::string file = timestampedPath(args_.screenshotDir, "gridtrace", ".png");
        try {
            writeTracedScreenshot(file);
            message_ = "screenshot: " + file;
            std::printf("screenshot: %s\n", file.c_str());
        } catch (const Error& e) {
            message_ = std::string("screenshot failed: ") + e.what();
            std::fprintf(stderr, "gridtrace: screenshot failed: %s\n", e.what());
        }
        std::fflush(stdout);
    }
    if (!path_.empty()) ++pathIndex_;
    updateTitle(t);
}

std::string Viewer::summary() const {
    const Percentiles p = stats_.overall();
    const VkExtent2D c = capacity();
    char buf[512];
    std::snprintf(buf, sizeof buf, "frames=%zu grid=%s res=%ux%u median_ms=%.4f p95_ms=%.4f mrays=%.3f accumulated=%u device=%s",
                  stats_.count(), gridKindName(shown_), c.width, c.height, p.median, p.p95, stats_.overallMrays(),
                  accumulation_.frames(), noSpaces(ctx_.deviceName()).c_str());
    return buf;
}

int Viewer::run() {
    std::printf("view: WASD move, Q/E down/up, right mouse button look, wheel speed, Shift x4; G grid, R reset, "
                "C print camera, P record path, F1 panel, F12 screenshot (Shift: with the panel), Esc quit\n");
    std::fflush(stdout);
    lastTime_ = now();
    const uint64_t frames = args_.frames > 0 ? uint64_t(args_.frames) : UINT64_MAX;
    while (!window_.shouldClose() && submitted_ < frames && (path_.empty() || pathIndex_ < path_.size())) {
        window_.pollEvents();
        if (window_.minimized()) {
            // Nothing to draw into: sleep until the window comes back.
            window_.waitEvents();
            continue;
        }
        if (rebuildSwapchain_ || window_.takeResized()) recreateSwapchain();
        frame();
    }
    // The frames still in flight, then what the run ends with.
    VK_CHECK(vkDeviceWaitIdle(ctx_.device()));
    for (uint32_t s = 0; s < Presenter::kFramesInFlight; ++s) collect(s);
    if (recording_) toggleRecording();
    if (!args_.screenshot.empty()) {
        writeTracedScreenshot(args_.screenshot);
        std::printf("wrote %s\n", args_.screenshot.c_str());
    }
    if (ctx_.validationEnabled() && (ctx_.validationErrors() > 0 || ctx_.validationWarnings() > 0))
        std::fprintf(stderr, "gridtrace: %u Vulkan validation errors, %u warnings\n", ctx_.validationErrors(),
                     ctx_.validationWarnings());
    std::printf("%s\n", summary().c_str());
    std::fflush(stdout);
    return ctx_.validationEnabled() && ctx_.validationErrors() > 0 ? 3 : 0;
}

}  // namespace gt::app
