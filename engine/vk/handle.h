#pragma once
// The one lifetime scheme for Vulkan objects: a move-only owner per handle that destroys it
// with the matching vkDestroy*/vkFree* call, given the parent it was made from (the device, or
// the instance for a surface). Members are declared in creation order, so C++'s reverse
// destruction order tears them down correctly. The instance, device and debug messenger are
// owned by vk::Context itself.
#include <utility>

#include <vulkan/vulkan.h>

namespace gt::vk {

template <typename Parent, typename T, auto Destroy>
class OwnedBy {
public:
    OwnedBy() = default;
    OwnedBy(Parent parent, T handle) : parent_(parent), handle_(handle) {}
    OwnedBy(OwnedBy&& o) noexcept : parent_(o.parent_), handle_(std::exchange(o.handle_, VK_NULL_HANDLE)) {}
    OwnedBy& operator=(OwnedBy&& o) noexcept {
        if (this != &o) {
            reset();
            parent_ = o.parent_;
            handle_ = std::exchange(o.handle_, VK_NULL_HANDLE);
        }
        return *this;
    }
    OwnedBy(const OwnedBy&) = delete;
    OwnedBy& operator=(const OwnedBy&) = delete;
    ~OwnedBy() { reset(); }

    void reset() {
        if (handle_ != VK_NULL_HANDLE) Destroy(parent_, handle_, nullptr);
        handle_ = VK_NULL_HANDLE;
    }
    T get() const { return handle_; }
    const T* ptr() const { return &handle_; }
    explicit operator bool() const { return handle_ != VK_NULL_HANDLE; }

private:
    Parent parent_ = VK_NULL_HANDLE;
    T handle_ = VK_NULL_HANDLE;
};

template <typename T, auto Destroy>
using Owned = OwnedBy<VkDevice, T, Destroy>;

using UniqueBuffer = Owned<VkBuffer, &vkDestroyBuffer>;
using UniqueBufferView = Owned<VkBufferView, &vkDestroyBufferView>;
using UniqueMemory = Owned<VkDeviceMemory, &vkFreeMemory>;
using UniqueShaderModule = Owned<VkShaderModule, &vkDestroyShaderModule>;
using UniquePipeline = Owned<VkPipeline, &vkDestroyPipeline>;
using UniquePipelineLayout = Owned<VkPipelineLayout, &vkDestroyPipelineLayout>;
using UniqueDescriptorSetLayout = Owned<VkDescriptorSetLayout, &vkDestroyDescriptorSetLayout>;
using UniqueDescriptorPool = Owned<VkDescriptorPool, &vkDestroyDescriptorPool>;
using UniqueCommandPool = Owned<VkCommandPool, &vkDestroyCommandPool>;
using UniqueFence = Owned<VkFence, &vkDestroyFence>;
using UniqueSemaphore = Owned<VkSemaphore, &vkDestroySemaphore>;
using UniqueQueryPool = Owned<VkQueryPool, &vkDestroyQueryPool>;
using UniqueImage = Owned<VkImage, &vkDestroyImage>;
using UniqueImageView = Owned<VkImageView, &vkDestroyImageView>;
using UniqueSampler = Owned<VkSampler, &vkDestroySampler>;
using UniqueRenderPass = Owned<VkRenderPass, &vkDestroyRenderPass>;
using UniqueFramebuffer = Owned<VkFramebuffer, &vkDestroyFramebuffer>;
using UniqueSwapchain = Owned<VkSwapchainKHR, &vkDestroySwapchainKHR>;
using UniqueSurface = OwnedBy<VkInstance, VkSurfaceKHR, &vkDestroySurfaceKHR>;

}  // namespace gt::vk
