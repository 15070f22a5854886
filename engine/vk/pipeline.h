#pragma once
// Compute pipelines from embedded SPIR-V with specialization constants, and a GPU timer.
#include <cstdint>
#include <string>
#include <vector>

#include "vk/context.h"
#include "vk/handle.h"

namespace gt::vk {

// Specialization constants, all 32-bit (bools as VkBool32).
class SpecConstants {
public:
    void set(uint32_t id, uint32_t value);
    VkSpecializationInfo info() const;
    // (id, value) pairs in the order set: what a pipeline cache keys variants by.
    std::vector<uint32_t> key() const;

private:
    std::vector<VkSpecializationMapEntry> entries_;
    std::vector<uint32_t> data_;
};

UniqueShaderModule createShaderModule(const Context& ctx, const uint32_t* code, size_t bytes);
UniquePipeline createComputePipeline(const Context& ctx, VkPipelineLayout layout, VkShaderModule module,
                                     const SpecConstants& spec);

// The compiler's statistics of a pipeline's executables ("name=value ..."), e.g. NVIDIA's
// register count; empty where VK_KHR_pipeline_executable_properties is not enabled.
std::string pipelineStatistics(const Context& ctx, VkPipeline pipeline);

// Pairs of timestamps around a span of commands, one pair per slot, so that frames in flight
// each time their own span and are read a few frames later without stalling (nvvk's
// ProfilerVK does the same).
class GpuTimer {
public:
    explicit GpuTimer(const Context& ctx, uint32_t slots = 1);
    void begin(VkCommandBuffer cmd, uint32_t slot = 0) const;  // resets the slot's pair, writes the first
    void end(VkCommandBuffer cmd, uint32_t slot = 0) const;
    // The slot's span in ms once its submission has completed: with wait, blocks until the
    // results are there; without, NaN when they are not yet. NaN when the device has no
    // timestamps.
    double milliseconds(uint32_t slot = 0, bool wait = true) const;

private:
    const Context* ctx_;
    uint32_t slots_;
    UniqueQueryPool pool_;
};

}  // namespace gt::vk
