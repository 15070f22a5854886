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

// Two timestamps around a span of commands; milliseconds once the submission has completed.
class GpuTimer {
public:
    explicit GpuTimer(const Context& ctx);
    void begin(VkCommandBuffer cmd) const;  // resets the pool and writes the first timestamp
    void end(VkCommandBuffer cmd) const;
    double milliseconds() const;             // NaN when the device has no timestamps

private:
    const Context* ctx_;
    UniqueQueryPool pool_;
};

}  // namespace gt::vk
