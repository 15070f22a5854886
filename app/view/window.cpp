#include "view/window.h"

#include <cstdlib>
#include <utility>

#include "vk/check.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace gt::app {

namespace {

std::string g_glfwError;  // the last GLFW error, for the one-line message
void onGlfwError(int, const char* description) { g_glfwError = description ? description : ""; }

const char* kHeadless = "the window needs a display; `gridtrace render` renders headless to a PNG";

}  // namespace

std::string Window::noDisplayReason() {
    const char* x = std::getenv("DISPLAY");
    const char* wl = std::getenv("WAYLAND_DISPLAY");
    if ((!x || !*x) && (!wl || !*wl)) return "no display (DISPLAY and WAYLAND_DISPLAY are not set)";
    return "";
}

Window::Window(uint32_t width, uint32_t height, const std::string& title) {
    if (const std::string why = noDisplayReason(); !why.empty()) throw Error(why + ": " + kHeadless);
    glfwSetErrorCallback(onGlfwError);
    if (!glfwInit()) throw Error("no display (GLFW could not start: " + g_glfwError + "): " + kHeadless);
    if (!glfwVulkanSupported()) {
        glfwTerminate();
        throw Error("GLFW finds no Vulkan loader for windows (" + g_glfwError + "): " + kHeadless);
    }
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    window_ = glfwCreateWindow(int(width), int(height), title.c_str(), nullptr, nullptr);
    if (!window_) {
        glfwTerminate();
        throw Error("cannot open a window (" + g_glfwError + "): " + kHeadless);
    }
    glfwSetWindowUserPointer(window_, this);
    glfwSetKeyCallback(window_, onKey);
    glfwSetScrollCallback(window_, onScroll);
    glfwSetFramebufferSizeCallback(window_, onFramebufferSize);
}

Window::~Window() {
    if (window_) glfwDestroyWindow(window_);
    glfwTerminate();
}

std::vector<const char*> Window::instanceExtensions() const {
    uint32_t n = 0;
    const char** names = glfwGetRequiredInstanceExtensions(&n);
    if (!names) throw Error("GLFW names no Vulkan instance extensions for windows (" + g_glfwError + ")");
    return std::vector<const char*>(names, names + n);
}

bool Window::presentationSupport(VkInstance instance, VkPhysicalDevice device, uint32_t family) {
    return glfwGetPhysicalDevicePresentationSupport(instance, device, family) == GLFW_TRUE;
}

vk::UniqueSurface Window::createSurface(VkInstance instance) const {
    VkSurfaceKHR surface = VK_NULL_HANDLE;
    VK_CHECK(glfwCreateWindowSurface(instance, window_, nullptr, &surface));
    return vk::UniqueSurface(instance, surface);
}

VkExtent2D Window::framebufferSize() const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return {uint32_t(w > 0 ? w : 0), uint32_t(h > 0 ? h : 0)};
}

bool Window::minimized() const {
    const VkExtent2D fb = framebufferSize();
    return fb.width == 0 || fb.height == 0 || glfwGetWindowAttrib(window_, GLFW_ICONIFIED) ||
           !glfwGetWindowAttrib(window_, GLFW_VISIBLE);
}

bool Window::shouldClose() const { return glfwWindowShouldClose(window_); }
void Window::requestClose() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }
void Window::setTitle(const std::string& title) { glfwSetWindowTitle(window_, title.c_str()); }
void Window::pollEvents() const { glfwPollEvents(); }
void Window::waitEvents() const { glfwWaitEventsTimeout(0.5); }

std::vector<Window::Key> Window::takeKeyPresses() { return std::exchange(keys_, {}); }
double Window::takeScroll() { return std::exchange(scroll_, 0.0); }
bool Window::takeResized() { return std::exchange(resized_, false); }

bool Window::keyDown(int key) const { return glfwGetKey(window_, key) == GLFW_PRESS; }
bool Window::rightButtonDown() const { return glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS; }
void Window::cursor(double& x, double& y) const { glfwGetCursorPos(window_, &x, &y); }

void Window::setCursorCaptured(bool captured) {
    if (captured == captured_) return;
    captured_ = captured;
    glfwSetInputMode(window_, GLFW_CURSOR, captured ? GLFW_CURSOR_DISABLED : GLFW_CURSOR_NORMAL);
}

void Window::onKey(GLFWwindow* w, int key, int, int action, int mods) {
    if (action != GLFW_PRESS) return;
    static_cast<Window*>(glfwGetWindowUserPointer(w))->keys_.push_back({key, mods});
}

void Window::onScroll(GLFWwindow* w, double, double dy) { static_cast<Window*>(glfwGetWindowUserPointer(w))->scroll_ += dy; }

void Window::onFramebufferSize(GLFWwindow* w, int, int) { static_cast<Window*>(glfwGetWindowUserPointer(w))->resized_ = true; }

}  // namespace gt::app
