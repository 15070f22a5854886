#pragma once
// The trace kernels' descriptor set layouts, made from the binding table in shared/layout.h
// (gpu::kBindings). The renderer's pipeline layout and each resident grid's descriptor sets use
// layouts made here; layouts made twice from the same table are identically defined, hence
// compatible, so a grid's set binds with any renderer's pipelines.
#include <cstdint>

#include "shared/layout.h"
#include "vk/context.h"
#include "vk/handle.h"

namespace gt {

VkDescriptorType traceDescriptorType(gpu::BindingType t);
// The layout of set gpu::kSetFrame or gpu::kSetGrid.
vk::UniqueDescriptorSetLayout createTraceSetLayout(const vk::Context& ctx, uint32_t set);
// A descriptor pool for `sets` sets of layout `set`.
vk::UniqueDescriptorPool createTracePool(const vk::Context& ctx, uint32_t set, uint32_t sets);

}  // namespace gt
