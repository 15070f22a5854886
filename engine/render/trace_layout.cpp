#include "render/trace_layout.h"

#include <algorithm>
#include <map>
#include <vector>

#include "util/error.h"
#include "vk/check.h"

namespace gt {

VkDescriptorType traceDescriptorType(gpu::BindingType t) {
    switch (t) {
        case gpu::BindingType::UniformDynamic: return VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC;
        case gpu::BindingType::Storage: return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        case gpu::BindingType::StorageDynamic: return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC;
        case gpu::BindingType::StorageImage: return VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
        case gpu::BindingType::UniformTexel: return VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    }
    return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}

vk::UniqueDescriptorSetLayout createTraceSetLayout(const vk::Context& ctx, uint32_t set) {
    std::vector<VkDescriptorSetLayoutBinding> bindings;
    for (const gpu::BindingDecl& b : gpu::kBindings)
        if (b.set == set) bindings.push_back({b.binding, traceDescriptorType(b.type), 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
    for (const gpu::ChunkBindingDecl& b : gpu::kChunkBindings)
        if (b.set == set)
            bindings.push_back({b.binding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, b.count, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
    VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    ci.bindingCount = uint32_t(bindings.size());
    ci.pBindings = bindings.data();
    VkDescriptorSetLayout layout;
    VK_CHECK(vkCreateDescriptorSetLayout(ctx.device(), &ci, nullptr, &layout));
    return vk::UniqueDescriptorSetLayout(ctx.device(), layout);
}

vk::UniqueDescriptorPool createTracePool(const vk::Context& ctx, uint32_t set, uint32_t sets) {
    std::map<VkDescriptorType, uint32_t> counts;
    for (const gpu::BindingDecl& b : gpu::kBindings)
        if (b.set == set) counts[traceDescriptorType(b.type)] += sets;
    for (const gpu::ChunkBindingDecl& b : gpu::kChunkBindings)
        if (b.set == set) counts[VK_DESCRIPTOR_TYPE_STORAGE_BUFFER] += b.count * sets;
    std::vector<VkDescriptorPoolSize> sizes;
    for (const auto& [type, count] : counts) sizes.push_back({type, count});
    VkDescriptorPoolCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    ci.maxSets = sets;
    ci.poolSizeCount = uint32_t(sizes.size());
    ci.pPoolSizes = sizes.data();
    VkDescriptorPool pool;
    VK_CHECK(vkCreateDescriptorPool(ctx.device(), &ci, nullptr, &pool));
    return vk::UniqueDescriptorPool(ctx.device(), pool);
}

VkFormat texelFormat(const gpu::TexelBindingDecl& t) {
    switch (t.components) {
        case 1: return t.isFloat ? VK_FORMAT_R32_SFLOAT : VK_FORMAT_R32_UINT;
        case 2: return t.isFloat ? VK_FORMAT_R32G32_SFLOAT : VK_FORMAT_R32G32_UINT;
        default: return t.isFloat ? VK_FORMAT_R32G32B32A32_SFLOAT : VK_FORMAT_R32G32B32A32_UINT;
    }
}

vk::UniqueBufferView createTexelView(const vk::Context& ctx, const vk::Buffer& buffer, const gpu::TexelBindingDecl& t) {
    const uint64_t texel = 4ull * t.components;
    VkBufferViewCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
    ci.buffer = buffer.get();
    ci.format = texelFormat(t);
    ci.offset = 0;
    ci.range = std::max<uint64_t>(1, std::min<uint64_t>(buffer.size / texel, ctx.limits().maxTexelBufferElements)) * texel;
    VkBufferView view;
    VK_CHECK(vkCreateBufferView(ctx.device(), &ci, nullptr, &view));
    return vk::UniqueBufferView(ctx.device(), view);
}

bool texelViewsFit(const vk::Context& ctx, const vk::Buffer* const bufs[gpu::kBindingCount]) {
    for (const gpu::TexelBindingDecl& t : gpu::kTexelBindings)
        if (bufs[t.source] && bufs[t.source]->size / (4ull * t.components) > ctx.limits().maxTexelBufferElements)
            return false;
    return true;
}

uint32_t chunkShift(uint64_t elements, uint64_t elementBytes, uint32_t slots, uint64_t maxRangeBytes,
                    uint64_t offsetAlignment, const std::string& what, const std::string& hint) {
    if (elements * elementBytes <= maxRangeBytes) return 0;
    uint32_t shift = 0;
    while ((elementBytes << (shift + 1)) <= maxRangeBytes) ++shift;
    const uint64_t chunkBytes = elementBytes << shift;
    const uint64_t chunks = (elements + (uint64_t(1) << shift) - 1) >> shift;
    if (chunkBytes % std::max<uint64_t>(offsetAlignment, 1) != 0)
        throw Error(what + ": chunks of " + std::to_string(chunkBytes) +
                    " bytes do not meet the device's minStorageBufferOffsetAlignment (" + std::to_string(offsetAlignment) + ")");
    if (chunks > 1 + slots)
        throw Error(what + ": " + std::to_string(elements) + " entries (" + std::to_string(elements * elementBytes) +
                    " bytes) need " + std::to_string(chunks) + " chunks of maxStorageBufferRange (" +
                    std::to_string(maxRangeBytes) + " bytes), more than the " + std::to_string(1 + slots) +
                    " the shaders bind; " + hint);
    return shift;
}

VkDeviceSize chunkRange(uint64_t bytes, uint64_t elementBytes, uint32_t shift, uint32_t c) {
    if (shift == 0) return VK_WHOLE_SIZE;
    const uint64_t chunk = elementBytes << shift, offset = uint64_t(c) * chunk;
    return std::min<uint64_t>(chunk, bytes - offset);
}

uint32_t chunkCount(uint64_t elements, uint32_t shift) {
    return shift ? uint32_t((elements + (uint64_t(1) << shift) - 1) >> shift) : 1u;
}

void writeChunkSlots(const vk::Context& ctx, VkDescriptorSet set, uint32_t binding, uint32_t slots,
                     const vk::Buffer& buffer, uint64_t elementBytes, uint32_t shift) {
    std::vector<VkDescriptorBufferInfo> chunks(slots);
    for (uint32_t i = 0; i < slots; ++i) {
        const uint64_t offset = shift ? (uint64_t(i) + 1) * (elementBytes << shift) : buffer.size;
        chunks[i] = offset < buffer.size
                        ? VkDescriptorBufferInfo{buffer.get(), offset, chunkRange(buffer.size, elementBytes, shift, i + 1)}
                        : VkDescriptorBufferInfo{buffer.get(), 0, chunkRange(buffer.size, elementBytes, shift, 0)};
    }
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = set;
    w.dstBinding = binding;
    w.descriptorCount = slots;
    w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    w.pBufferInfo = chunks.data();
    vkUpdateDescriptorSets(ctx.device(), 1, &w, 0, nullptr);
}

}  // namespace gt
