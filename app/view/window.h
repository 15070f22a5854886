#pragma once
// The desktop window (GLFW, no client API): size and state, the Vulkan surface, and the input
// the viewer reads each frame. GLFW is used only under app/view/.
#include <cstdint>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "vk/handle.h"

struct GLFWwindow;

namespace gt::app {

class Window {
public:
    // Opens a window of width x height screen units. gt::Error, naming `gridtrace render` as the
    // headless way, when there is no display (DISPLAY and WAYLAND_DISPLAY unset) or GLFW cannot
    // start.
    Window(uint32_t width, uint32_t height, const std::string& title);
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;

    // Before opening a window: whether there is a display to open it on (else why not, else "").
    static std::string noDisplayReason();

    GLFWwindow* handle() const { return window_; }
    // The instance extensions a surface needs, and whether a queue family can present here
    // (both without a surface, for vk::ContextOptions).
    std::vector<const char*> instanceExtensions() const;
    static bool presentationSupport(VkInstance instance, VkPhysicalDevice device, uint32_t family);
    vk::UniqueSurface createSurface(VkInstance instance) const;

    // Framebuffer size in pixels (differs from the window size on HiDPI screens).
    VkExtent2D framebufferSize() const;
    // Iconified, unmapped, or of zero size: nothing to draw into.
    bool minimized() const;
    bool shouldClose() const;
    void requestClose();
    void setTitle(const std::string& title);
    void pollEvents() const;
    void waitEvents() const;  // sleeps until something happens (while minimised)

    // Input since the last call.
    struct Key {
        int key, mods;
    };
    std::vector<Key> takeKeyPresses();
    double takeScroll();
    bool takeResized();  // the framebuffer size changed
    // Held keys and the mouse.
    bool keyDown(int key) const;
    bool rightButtonDown() const;
    void cursor(double& x, double& y) const;
    void setCursorCaptured(bool captured);  // hidden and unbounded while mouse-looking

private:
    static void onKey(GLFWwindow* w, int key, int scancode, int action, int mods);
    static void onScroll(GLFWwindow* w, double dx, double dy);
    static void onFramebufferSize(GLFWwindow* w, int width, int height);

    GLFWwindow* window_ = nullptr;
    std::vector<Key> keys_;
    double scroll_ = 0;
    bool resized_ = false;
    bool captured_ = false;
};

}  // namespace gt::app
