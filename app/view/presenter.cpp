#include "view/presenter.h"

#include <algorithm>

#include "vk/check.h"

namespace gt::app {

namespace {

vk::UniqueSemaphore makeSemaphore(VkDevice device) {
    VkSemaphoreCreateInfo ci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VkSemaphore s;
    VK_CHECK(vkCreateSemaphore(device, &ci, nullptr, &s));
    return vk::UniqueSemaphore(device, s);
}

}  // namespace

Presenter::Presenter(const vk::Context& ctx, VkSurfaceKHR surface, VkExtent2D framebuffer, bool vsync)
    : ctx_(ctx), surface_(surface) {
    VkBool32 supported = VK_FALSE;
    VK_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(ctx.physicalDevice(), ctx.queueFamily(), surface, &supported));
    if (!supported) throw Error(ctx.deviceName() + " cannot present to this window from its compute queue");
    choosePresentation(vsync);

    // The render pass the UI is drawn in: over the blitted image (load), then to presentation.
    VkAttachmentDescription color{};
    color.format = format_.format;
    color.samples = VK_SAMPLE_COUNT_1_BIT;
    color.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
    color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    color.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    color.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    color.initialLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    color.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription sub{};
    sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    sub.colorAttachmentCount = 1;
    sub.pColorAttachments = &ref;
    VkSubpassDependency deps[2] = {};
    deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;  // after the blit's writes
    deps[0].dstSubpass = 0;
    deps[0].srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    deps[0].srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    deps[1].srcSubpass = 0;  // before a copy of the window (Shift+F12)
    deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
    deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    VkRenderPassCreateInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    rp.attachmentCount = 1;
    rp.pAttachments = &color;
    rp.subpassCount = 1;
    rp.pSubpasses = &sub;
    rp.dependencyCount = 2;
    rp.pDependencies = deps;
    VkRenderPass pass;
    VK_CHECK(vkCreateRenderPass(ctx.device(), &rp, nullptr, &pass));
    renderPass_ = vk::UniqueRenderPass(ctx.device(), pass);

    // Frames in flight: a command buffer, a fence (signalled: no frame pending) and an acquire
    // semaphore each.
    pool_ = vk::createCommandPool(ctx);
    vk::allocateCommandBuffers(ctx, pool_.get(), kFramesInFlight, cmds_);
    for (uint32_t i = 0; i < kFramesInFlight; ++i) {
        VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        fi.flags = VK_FENCE_CREATE_SIGNALED_BIT;
        VkFence f;
        VK_CHECK(vkCreateFence(ctx.device(), &fi, nullptr, &f));
        fences_[i] = vk::UniqueFence(ctx.device(), f);
        acquired_[i] = makeSemaphore(ctx.device());
    }
    createSwapchain(framebuffer);
}

Presenter::~Presenter() { vkDeviceWaitIdle(ctx_.device()); }

// UNORM colour (the traced image is already gamma-encoded, and so are the UI's colours), and
// FIFO for vsync, else mailbox or immediate where offered.
void Presenter::choosePresentation(bool vsync) {
    VkPhysicalDevice pd = ctx_.physicalDevice();
    uint32_t n = 0;
    VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(pd, surface_, &n, nullptr));
    std::vector<VkSurfaceFormatKHR> formats(n);
    VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(pd, surface_, &n, formats.data()));
    if (formats.empty()) throw Error("the window's surface offers no formats");
    format_ = formats[0];
    for (VkFormat want : {VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_B8G8R8A8_UNORM}) {
        auto it = std::find_if(formats.begin(), formats.end(), [&](const VkSurfaceFormatKHR& f) {
            return f.format == want && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
        });
        if (it != formats.end()) format_ = *it;
    }
    VkFormatProperties fp;
    vkGetPhysicalDeviceFormatProperties(pd, format_.format, &fp);
    if (!(fp.optimalTilingFeatures & VK_FORMAT_FEATURE_BLIT_DST_BIT))
        throw Error("the window's surface format cannot be a blit destination on " + ctx_.deviceName());

    VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(pd, surface_, &n, nullptr));
    std::vector<VkPresentModeKHR> modes(n);
    VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(pd, surface_, &n, modes.data()));
    auto offered = [&](VkPresentModeKHR m) { return std::find(modes.begin(), modes.end(), m) != modes.end(); };
    presentMode_ = VK_PRESENT_MODE_FIFO_KHR;  // always offered
    if (!vsync) {
        if (offered(VK_PRESENT_MODE_MAILBOX_KHR)) presentMode_ = VK_PRESENT_MODE_MAILBOX_KHR;
        else if (offered(VK_PRESENT_MODE_IMMEDIATE_KHR)) presentMode_ = VK_PRESENT_MODE_IMMEDIATE_KHR;
    }
}

const char* Presenter::presentModeName() const {
    switch (presentMode_) {
        case VK_PRESENT_MODE_MAILBOX_KHR: return "mailbox";
        case VK_PRESENT_MODE_IMMEDIATE_KHR: return "immediate";
        case VK_PRESENT_MODE_FIFO_RELAXED_KHR: return "fifo relaxed";
        default: return "fifo (vsync)";
    }
}

void Presenter::recreate(VkExtent2D framebuffer) {
    VK_CHECK(vkDeviceWaitIdle(ctx_.device()));
    createSwapchain(framebuffer);
}

void Presenter::createSwapchain(VkExtent2D framebuffer) {
    VkSurfaceCapabilitiesKHR caps;
    VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx_.physicalDevice(), surface_, &caps));
    // The surface's size where it has one, else the framebuffer's, within its limits.
    VkExtent2D e = caps.currentExtent;
    if (e.width == 0xFFFFFFFFu) e = framebuffer;
    e.width = std::clamp(e.width, caps.minImageExtent.width, caps.maxImageExtent.width);
    e.height = std::clamp(e.height, caps.minImageExtent.height, caps.maxImageExtent.height);
    if (!(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_DST_BIT))
        throw Error("the window's swapchain images cannot be blitted to (no TRANSFER_DST usage)");
    transferSrc_ = caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    uint32_t count = std::max(caps.minImageCount + 1, kFramesInFlight);
    if (caps.maxImageCount) count = std::min(count, caps.maxImageCount);

    VkSwapchainCreateInfoKHR ci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    ci.surface = surface_;
    ci.minImageCount = count;
    ci.imageFormat = format_.format;
    ci.imageColorSpace = format_.colorSpace;
    ci.imageExtent = e;
    ci.imageArrayLayers = 1;
    ci.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                    (transferSrc_ ? VK_IMAGE_USAGE_TRANSFER_SRC_BIT : 0);
    ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    ci.preTransform = (caps.supportedTransforms & VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR)
                          ? VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR
                          : caps.currentTransform;
    ci.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    for (VkCompositeAlphaFlagBitsKHR a : {VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR, VK_COMPOSITE_ALPHA_INHERIT_BIT_KHR,
                                          VK_COMPOSITE_ALPHA_PRE_MULTIPLIED_BIT_KHR, VK_COMPOSITE_ALPHA_POST_MULTIPLIED_BIT_KHR})
        if (caps.supportedCompositeAlpha & a) {
            ci.compositeAlpha = a;
            break;
        }
    ci.presentMode = presentMode_;
    ci.clipped = VK_TRUE;
    ci.oldSwapchain = swapchain_.get();
    VkSwapchainKHR sc;
    VK_CHECK(vkCreateSwapchainKHR(ctx_.device(), &ci, nullptr, &sc));
    // The old swapchain's views and framebuffers go first, then the old swapchain itself.
    framebuffers_.clear();
    views_.clear();
    swapchain_ = vk::UniqueSwapchain(ctx_.device(), sc);
    extent_ = e;

    uint32_t n = 0;
    VK_CHECK(vkGetSwapchainImagesKHR(ctx_.device(), sc, &n, nullptr));
    images_.resize(n);
    VK_CHECK(vkGetSwapchainImagesKHR(ctx_.device(), sc, &n, images_.data()));
    for (VkImage image : images_) {
        VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        vi.image = image;
        vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
        vi.format = format_.format;
        vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        VkImageView view;
        VK_CHECK(vkCreateImageView(ctx_.device(), &vi, nullptr, &view));
        views_.emplace_back(ctx_.device(), view);
        VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
        fi.renderPass = renderPass_.get();
        fi.attachmentCount = 1;
        fi.pAttachments = &view;
        fi.width = e.width;
        fi.height = e.height;
        fi.layers = 1;
        VkFramebuffer fb;
        VK_CHECK(vkCreateFramebuffer(ctx_.device(), &fi, nullptr, &fb));
        framebuffers_.emplace_back(ctx_.device(), fb);
    }
    while (renderFinished_.size() < images_.size()) renderFinished_.push_back(makeSemaphore(ctx_.device()));
}

bool Presenter::waitSlot(uint32_t& slot) {
    slot = next_;
    ctx_.waitFence(fences_[slot].get(), "frame in flight");
    return true;
}

bool Presenter::begin(uint32_t slot, Frame& f) {
    uint32_t index = 0;
    const VkResult r = vkAcquireNextImageKHR(ctx_.device(), swapchain_.get(), UINT64_MAX, acquired_[slot].get(),
                                             VK_NULL_HANDLE, &index);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) return false;
    if (r != VK_SUCCESS && r != VK_SUBOPTIMAL_KHR) vk::throwVkError(r, "vkAcquireNextImageKHR", __FILE__, __LINE__);
    // Only now is a frame sure to be submitted on this slot.
    VK_CHECK(vkResetFences(ctx_.device(), 1, fences_[slot].ptr()));
    f.slot = slot;
    f.imageIndex = index;
    f.cmd = cmds_[slot];
    f.image = images_[index];
    f.framebuffer = framebuffers_[index].get();
    VK_CHECK(vkResetCommandBuffer(f.cmd, 0));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(f.cmd, &bi));
    return true;
}

bool Presenter::end(const Frame& f) {
    VK_CHECK(vkEndCommandBuffer(f.cmd));
    const VkPipelineStageFlags waitStage = VK_PIPELINE_STAGE_TRANSFER_BIT;
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.waitSemaphoreCount = 1;
    si.pWaitSemaphores = acquired_[f.slot].ptr();
    si.pWaitDstStageMask = &waitStage;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &f.cmd;
    si.signalSemaphoreCount = 1;
    si.pSignalSemaphores = renderFinished_[f.imageIndex].ptr();
    VK_CHECK(vkQueueSubmit(ctx_.queue(), 1, &si, fences_[f.slot].get()));
    next_ = (next_ + 1) % kFramesInFlight;

    VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    pi.waitSemaphoreCount = 1;
    pi.pWaitSemaphores = renderFinished_[f.imageIndex].ptr();
    pi.swapchainCount = 1;
    pi.pSwapchains = swapchain_.ptr();
    pi.pImageIndices = &f.imageIndex;
    const VkResult r = vkQueuePresentKHR(ctx_.queue(), &pi);
    if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) return false;
    if (r != VK_SUCCESS) vk::throwVkError(r, "vkQueuePresentKHR", __FILE__, __LINE__);
    return true;
}

void Presenter::waitFrame(const Frame& f) const { ctx_.waitFence(fences_[f.slot].get(), "frame"); }

}  // namespace gt::app
