#include "render/trace_layout.h"

#include <map>
#include <vector>

#include "vk/check.h"

namespace gt {

VkDescriptorType traceDescriptorType(gpu::BindingType t) {
    switch (t) {
        case gpu::BindingType::UniformDynamic: return VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC;
        case gpu::BindingType::Storage: return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        case gpu::BindingType::StorageDynamic: return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC;
        case gpu::BindingType::StorageImage: return VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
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

}  // namespace gt
