#pragma once
// The trace kernels' descriptor set layouts, made from the binding table in shared/layout.h
// (gpu::kBindings). The renderer's pipeline layout and each resident grid's descriptor sets use
// layouts made here; layouts made twice from the same table are identically defined, hence
// compatible, so a grid's set binds with any renderer's pipelines.
#include <cstdint>
#include <string>

#include "shared/layout.h"
#include "vk/buffer.h"
#include "vk/context.h"
#include "vk/handle.h"

namespace gt {

VkDescriptorType traceDescriptorType(gpu::BindingType t);
// The layout of set gpu::kSetFrame or gpu::kSetGrid.
vk::UniqueDescriptorSetLayout createTraceSetLayout(const vk::Context& ctx, uint32_t set);
// A descriptor pool for `sets` sets of layout `set`.
vk::UniqueDescriptorPool createTracePool(const vk::Context& ctx, uint32_t set, uint32_t sets);

// Texel views (kSpecTexelLoads): a view of `buffer` as the texels of view t (no more of them than
// the device's maxTexelBufferElements), and whether every texel binding whose source binding a
// set binds (`bufs`, by binding; null where the set does not bind it) fits its buffer in one view.
vk::UniqueBufferView createTexelView(const vk::Context& ctx, const vk::Buffer& buffer, const gpu::TexelBindingDecl& t);
bool texelViewsFit(const vk::Context& ctx, const vk::Buffer* const bufs[gpu::kBindingCount]);

// Arrays bound in chunks past one descriptor's range (the references, the triangles; layout.h):
// chunk 0 at the array's own binding, chunks 1.. at the elements of a binding array.
// How an array of `elements` entries of `elementBytes` (a power of two) is bound in up to
// 1 + slots chunks: 0 when one descriptor holds it, else log2 of the entries per chunk. Throws
// gt::Error naming `what` (and `hint`, what to do instead) when more chunks are needed.
uint32_t chunkShift(uint64_t elements, uint64_t elementBytes, uint32_t slots, uint64_t maxRangeBytes,
                    uint64_t offsetAlignment, const std::string& what, const std::string& hint);
// Chunks an array of `elements` entries takes at this shift (1 when bound whole).
uint32_t chunkCount(uint64_t elements, uint32_t shift);
// Bytes of chunk c of an array of `bytes` bound in chunks of 2^shift entries of `elementBytes`
// (VK_WHOLE_SIZE when shift is 0).
VkDeviceSize chunkRange(uint64_t bytes, uint64_t elementBytes, uint32_t shift, uint32_t c);
// Writes chunks 1..slots of `buffer` into the binding array `binding` of `set`; slots past the
// last chunk bind chunk 0 again (every descriptor must be valid).
void writeChunkSlots(const vk::Context& ctx, VkDescriptorSet set, uint32_t binding, uint32_t slots,
                     const vk::Buffer& buffer, uint64_t elementBytes, uint32_t shift);

}  // namespace gt
