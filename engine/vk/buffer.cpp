#include "vk/buffer.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "vk/check.h"

namespace gt::vk {

namespace {

std::string mib(uint64_t bytes) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1f MiB", double(bytes) / 1048576.0);
    return std::to_string(bytes) + " bytes, " + buf;
}

// A failed vkCreateBuffer / vkAllocateMemory: what was being allocated, its size, the device's
// heap, and the result by name (out of memory is the likely one for a large scene).
[[noreturn]] void allocationFailed(const Context& ctx, VkResult r, const char* call, const std::string& what,
                                   uint64_t bytes) {
    const bool oom = r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY;
    throw Error(std::string(oom ? "out of memory" : "failed") + " (" + resultName(r) + " from " + call +
                ") allocating the " + what + " buffer (" + mib(bytes) + ") on " + ctx.deviceName() +
                " (largest device-local heap " + mib(ctx.bufferLimits().deviceLocalHeap) +
                "); use a smaller scene, the uniform grid or a smaller --lambda");
}

// GT_FAIL_ALLOCATION=NAME: the allocation of every buffer whose name contains NAME fails with
// VK_ERROR_OUT_OF_DEVICE_MEMORY, so tests can check what an out-of-memory device reports.
bool injectedFailure(const std::string& what) {
    const char* env = std::getenv("GT_FAIL_ALLOCATION");
    return env && *env && what.find(env) != std::string::npos;
}

}  // namespace

Buffer createBuffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use,
                    const std::string& what, bool boundInChunks) {
    const VkPhysicalDeviceLimits& lim = ctx.limits();
    if ((usage & VK_BUFFER_USAGE_STORAGE_BUFFER_BIT) && !boundInChunks && size > lim.maxStorageBufferRange)
        throw Error("the " + what + " buffer needs " + std::to_string(size) + " bytes, more than this device's "
                    "maxStorageBufferRange (" + std::to_string(lim.maxStorageBufferRange) + " bytes) on " +
                    ctx.deviceName() + "; use a smaller scene or a coarser grid (--lambda)");
    if (size > ctx.bufferLimits().allocation)
        throw Error("the " + what + " buffer needs " + mib(size) + ", more than this device's maxMemoryAllocationSize (" +
                    mib(ctx.bufferLimits().allocation) + ") on " + ctx.deviceName() +
                    "; use a smaller scene, the uniform grid or a smaller --lambda");
    Buffer b;
    b.size = std::max<VkDeviceSize>(size, 16);
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = b.size;
    bi.usage = usage;
    bi.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VkBuffer buf;
    if (VkResult r = vkCreateBuffer(ctx.device(), &bi, nullptr, &buf); r != VK_SUCCESS)
        allocationFailed(ctx, r, "vkCreateBuffer", what, b.size);
    b.buffer = UniqueBuffer(ctx.device(), buf);

    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(ctx.device(), buf, &req);
    VkMemoryPropertyFlags required = 0, preferred = 0;
    switch (use) {
        case MemoryUse::DeviceLocal: required = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT; break;
        case MemoryUse::Upload:
            required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
            preferred = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
            break;
        case MemoryUse::Readback:
            required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
            preferred = VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
            break;
    }
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = ctx.findMemoryType(req.memoryTypeBits, required, preferred);
    VkDeviceMemory mem;
    const VkResult r = injectedFailure(what) ? VK_ERROR_OUT_OF_DEVICE_MEMORY : vkAllocateMemory(ctx.device(), &ai, nullptr, &mem);
    if (r != VK_SUCCESS) allocationFailed(ctx, r, "vkAllocateMemory", what, req.size);
    b.memory = UniqueMemory(ctx.device(), mem);
    VK_CHECK(vkBindBufferMemory(ctx.device(), buf, mem, 0));
    const VkMemoryPropertyFlags flags = ctx.memoryProperties().memoryTypes[ai.memoryTypeIndex].propertyFlags;
    if (flags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) VK_CHECK(vkMapMemory(ctx.device(), mem, 0, VK_WHOLE_SIZE, 0, &b.mapped));
    return b;
}

Buffer createStorageBuffer(const Context& ctx, const void* data, VkDeviceSize bytes, const std::string& what,
                           bool boundInChunks) {
    Buffer b = createBuffer(ctx, bytes,
                            VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT |
                                VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                            MemoryUse::DeviceLocal, what, boundInChunks);
    if (bytes == 0 || !data) return b;
    if (b.mapped) {
        std::memcpy(b.mapped, data, bytes);
        return b;
    }
    Buffer staging = createBuffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUse::Upload, what + " staging");
    std::memcpy(staging.mapped, data, bytes);
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        VkBufferCopy region{0, 0, bytes};
        vkCmdCopyBuffer(cmd, staging.get(), b.get(), 1, &region);
    });
    return b;
}

void readBuffer(const Context& ctx, const Buffer& src, void* dst, VkDeviceSize bytes) {
    if (bytes == 0) return;
    if (src.mapped) {
        std::memcpy(dst, src.mapped, bytes);
        return;
    }
    Buffer staging = createBuffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Readback, "readback");
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        VkBufferCopy region{0, 0, bytes};
        vkCmdCopyBuffer(cmd, src.get(), staging.get(), 1, &region);
    });
    std::memcpy(dst, staging.mapped, bytes);
}

}  // namespace gt::vk
