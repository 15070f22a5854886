#pragma once
// Buffers: device-local (filled through a staging copy when not host-visible), host-visible
// upload buffers (persistently mapped) and readback buffers (host-cached where available).
#include <cstdint>
#include <string>

#include "vk/context.h"
#include "vk/handle.h"

namespace gt::vk {

enum class MemoryUse { DeviceLocal, Upload, Readback };

struct Buffer {
    UniqueBuffer buffer;
    UniqueMemory memory;
    VkDeviceSize size = 0;
    void* mapped = nullptr;  // non-null for host-visible memory
    VkBuffer get() const { return buffer.get(); }
};

// `what` names the buffer in error messages (e.g. "triangles"). Sizes of 0 allocate 16 bytes.
// Storage buffers larger than maxStorageBufferRange are refused with a message naming the limit,
// unless boundInChunks (the caller binds it in ranges within the limit); any buffer larger than
// maxMemoryAllocationSize is refused likewise. A failed vkCreateBuffer or vkAllocateMemory
// (out of device or host memory) throws gt::Error naming the buffer, its size and the heap.
Buffer createBuffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use,
                    const std::string& what, bool boundInChunks = false);
// Device-local storage buffer holding `bytes` of data (staging copy when not mappable).
Buffer createStorageBuffer(const Context& ctx, const void* data, VkDeviceSize bytes, const std::string& what,
                           bool boundInChunks = false);
// Copies `bytes` from the start of a buffer into host memory (directly or via a staging buffer).
void readBuffer(const Context& ctx, const Buffer& src, void* dst, VkDeviceSize bytes);

}  // namespace gt::vk
