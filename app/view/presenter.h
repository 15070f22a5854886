#pragma once
// Presentation: the swapchain (sized from the framebuffer, rebuilt on resize and when the
// surface reports it out of date or suboptimal), the render pass the UI is drawn in, and the
// frames in flight, each with its own command buffer, fence and acquire semaphore (the
// render-finished semaphores are one per swapchain image, as presentation requires). Nothing
// here is allocated per frame.
#include <cstdint>
#include <vector>

#include "vk/context.h"
#include "vk/handle.h"

namespace gt::app {

class Presenter {
public:
    static constexpr uint32_t kFramesInFlight = 2;

    Presenter(const vk::Context& ctx, VkSurfaceKHR surface, VkExtent2D framebuffer, bool vsync);
    ~Presenter();
    Presenter(const Presenter&) = delete;
    Presenter& operator=(const Presenter&) = delete;

    // Rebuilds the swapchain for this framebuffer size (waits for the device to be idle).
    void recreate(VkExtent2D framebuffer);

    struct Frame {
        uint32_t slot = 0;        // frame in flight, 0..kFramesInFlight-1 (also the renderer's frame slot)
        uint32_t imageIndex = 0;
        VkCommandBuffer cmd = VK_NULL_HANDLE;  // begun, ready to record
        VkImage image = VK_NULL_HANDLE;        // the swapchain image, in UNDEFINED layout
        VkFramebuffer framebuffer = VK_NULL_HANDLE;
    };
    // Waits until the next slot's previous frame has completed (so its results can be read),
    // then acquires a swapchain image and begins the slot's command buffer. False when the
    // swapchain is out of date (call recreate, then try again); the slot stays signalled.
    bool waitSlot(uint32_t& slot);
    bool begin(uint32_t slot, Frame& f);
    // Ends the command buffer, submits it (waiting for the image at the transfer stage, where the
    // first use of the image is) and presents. False when the swapchain should be rebuilt.
    bool end(const Frame& f);
    // Blocks until the slot's submission has completed (for a copy read back at once).
    void waitFrame(const Frame& f) const;

    VkExtent2D extent() const { return extent_; }
    VkFormat format() const { return format_.format; }
    bool bgra() const { return format_.format == VK_FORMAT_B8G8R8A8_UNORM; }
    bool canReadBack() const { return transferSrc_; }  // Shift+F12: the swapchain image can be copied
    VkRenderPass renderPass() const { return renderPass_.get(); }
    uint32_t imageCount() const { return uint32_t(images_.size()); }
    VkPresentModeKHR presentMode() const { return presentMode_; }
    const char* presentModeName() const;

private:
    void choosePresentation(bool vsync);
    void createSwapchain(VkExtent2D framebuffer);

    const vk::Context& ctx_;
    VkSurfaceKHR surface_;
    VkSurfaceFormatKHR format_{};
    VkPresentModeKHR presentMode_ = VK_PRESENT_MODE_FIFO_KHR;
    bool transferSrc_ = false;
    VkExtent2D extent_{0, 0};
    vk::UniqueRenderPass renderPass_;
    vk::UniqueSwapchain swapchain_;
    std::vector<VkImage> images_;
    std::vector<vk::UniqueImageView> views_;
    std::vector<vk::UniqueFramebuffer> framebuffers_;
    std::vector<vk::UniqueSemaphore> renderFinished_;  // per swapchain image; only ever grows
    vk::UniqueCommandPool pool_;
    VkCommandBuffer cmds_[kFramesInFlight] = {};
    vk::UniqueFence fences_[kFramesInFlight];
    vk::UniqueSemaphore acquired_[kFramesInFlight];
    uint32_t next_ = 0;
};

}  // namespace gt::app
