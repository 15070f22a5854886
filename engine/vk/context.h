#pragma once
// Vulkan context: instance (+ validation layers and a debug messenger that counts errors),
// physical-device choice, one compute queue (that can also draw and present when a window
// asks), a command pool, and one-shot submissions.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "vk/handle.h"

namespace gt::vk {

struct ContextOptions {
    bool validation = false;         // VK_LAYER_KHRONOS_validation + debug messenger
    std::string device;              // "" = best (discrete > integrated > virtual > CPU),
                                     // a number = index in enumeration order, else a name substring
    bool quiet = false;              // don't print the chosen device
    std::vector<const char*> instanceExtensions;  // extra, e.g. from glfwGetRequiredInstanceExtensions
    std::vector<const char*> deviceExtensions;    // extra, e.g. VK_KHR_swapchain
    // Set by a window (which knows how to ask, e.g. glfwGetPhysicalDevicePresentationSupport):
    // whether queue family `family` of `device` can present to it. When set, only devices with
    // a family offering compute, graphics and presentation are chosen, and that family is used.
    std::function<bool(VkInstance instance, VkPhysicalDevice device, uint32_t family)> presentSupport;
};

struct DeviceInfo {
    uint32_t index = 0;
    std::string name;
    VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
    uint32_t apiVersion = 0;
    uint32_t driverVersion = 0;
};

class Context {
public:
    explicit Context(const ContextOptions& options = {});
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    // All physical devices, for --list-devices and --device.
    static std::vector<DeviceInfo> listDevices();

    VkInstance instance() const { return instance_; }
    VkPhysicalDevice physicalDevice() const { return physical_; }
    VkDevice device() const { return device_; }
    VkQueue queue() const { return queue_; }
    uint32_t queueFamily() const { return queueFamily_; }
    VkCommandPool commandPool() const { return pool_.get(); }

    const VkPhysicalDeviceProperties& properties() const { return props_; }
    const VkPhysicalDeviceLimits& limits() const { return props_.limits; }
    const DeviceInfo& info() const { return info_; }
    // The sizes one buffer must fit: a descriptor's range (maxStorageBufferRange), one allocation
    // (maxMemoryAllocationSize, VK 1.1; 2^32 where the device does not say) and the largest
    // device-local heap; and the texels a texel-buffer view may hold (maxTexelBufferElements).
    // GT_DEVICE_LIMITS (e.g. "storage_range=65536,allocation=1048576,heap=...,texel_elements=...",
    // bytes, texels) lowers them for tests of the fit check, the chunked bindings and the texel
    // views' fallback; limits() then reports the lowered maxStorageBufferRange and
    // maxTexelBufferElements too.
    struct BufferLimits {
        uint64_t storageRange = 0, allocation = 0, deviceLocalHeap = 0, texelElements = 0;
    };
    const BufferLimits& bufferLimits() const { return bufferLimits_; }
    std::string deviceName() const { return info_.name; }
    // Driver name and version text where the driver reports them (VK_KHR_driver_properties), else "".
    const std::string& driver() const { return driver_; }
    bool isCpu() const { return info_.type == VK_PHYSICAL_DEVICE_TYPE_CPU; }
    // Streaming multiprocessors / compute units where the device reports them
    // (VK_NV_shader_sm_builtins); for a CPU device the number of hardware threads; else 0.
    uint32_t computeUnits() const { return computeUnits_; }
    uint32_t warpsPerUnit() const { return warpsPerUnit_; }
    // VK_KHR_pipeline_executable_properties enabled: compilers' statistics (registers, ...).
    bool pipelineStatsSupported() const { return pipelineStats_; }
    bool timestampsSupported() const { return timestampValidBits_ > 0; }
    uint32_t timestampValidBits() const { return timestampValidBits_; }
    bool validationEnabled() const { return validation_; }

    // Messages of severity ERROR reported by the validation layers so far.
    uint32_t validationErrors() const { return validationErrors_.load(); }
    uint32_t validationWarnings() const { return validationWarnings_.load(); }

    uint32_t findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required,
                            VkMemoryPropertyFlags preferred = 0) const;
    const VkPhysicalDeviceMemoryProperties& memoryProperties() const { return memProps_; }

    // Records into a fresh primary command buffer, submits, waits for completion.
    void submitAndWait(const std::function<void(VkCommandBuffer)>& record) const;
    // Waits for a fence and turns VK_ERROR_DEVICE_LOST / timeouts into gt::Error.
    // The wait is GT_GPU_TIMEOUT_S seconds (default 600: a software rasterizer on two cores can
    // take minutes on big frames); past it the message reports a likely hang and the process
    // ends at once with exit status 1 (the work may still run: nothing it uses can be freed).
    void waitFence(VkFence fence, const char* what) const;
    static uint64_t waitTimeoutSeconds();
    // vkQueueSubmit on the queue; a lost device or no memory throws gt::Error naming `what`.
    void submit(const VkSubmitInfo& info, VkFence fence, const char* what) const;

    static VKAPI_ATTR VkBool32 VKAPI_CALL debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                        VkDebugUtilsMessageTypeFlagsEXT types,
                                                        const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                        void* user);

private:
    void createInstanceAndMessenger(const ContextOptions& options);
    void choosePhysicalDevice(const ContextOptions& options);
    void queryDeviceInfo();
    void createDevice(const ContextOptions& options);
    void queryBufferLimits();

    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkPhysicalDevice physical_ = VK_NULL_HANDLE;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    uint32_t queueFamily_ = 0;
    std::string driver_;
    VkPhysicalDeviceProperties props_{};
    VkPhysicalDeviceMemoryProperties memProps_{};
    DeviceInfo info_;
    BufferLimits bufferLimits_;
    uint32_t computeUnits_ = 0;
    uint32_t warpsPerUnit_ = 0;
    bool pipelineStats_ = false;
    uint32_t timestampValidBits_ = 0;
    bool validation_ = false;
    std::atomic<uint32_t> validationErrors_{0};
    std::atomic<uint32_t> validationWarnings_{0};
    UniqueCommandPool pool_;  // destroyed (reset) explicitly before the device
};

// A resettable command pool on the context's queue family, and command buffers from it.
UniqueCommandPool createCommandPool(const Context& ctx);
void allocateCommandBuffers(const Context& ctx, VkCommandPool pool, uint32_t count, VkCommandBuffer* out);

}  // namespace gt::vk
