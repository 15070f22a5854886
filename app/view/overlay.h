#pragma once
// Dear ImGui over the traced image: its context, the GLFW and Vulkan backends that Debian's
// libimgui ships, and the fonts' upload. The panel's contents are drawn by ui_panel.h.
#include <cstdint>

#include "vk/context.h"
#include "vk/handle.h"

struct GLFWwindow;

namespace gt::app {

class Overlay {
public:
    // After the window's own input callbacks are installed (the backend chains to them).
    Overlay(const vk::Context& ctx, GLFWwindow* window, VkRenderPass renderPass, uint32_t imageCount);
    ~Overlay();
    Overlay(const Overlay&) = delete;
    Overlay& operator=(const Overlay&) = delete;

    void newFrame();
    // Draws the frame's UI into the current render pass (an empty frame when hidden).
    void render(VkCommandBuffer cmd, bool visible);
    // The UI has the keyboard (a text field) or the mouse (over a window, dragging).
    bool wantsKeyboard() const;
    bool wantsMouse() const;
    bool active() const;  // an item is being edited or dragged

private:
    vk::UniqueDescriptorPool pool_;
};

}  // namespace gt::app
