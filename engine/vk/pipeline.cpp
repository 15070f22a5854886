#include "vk/pipeline.h"

#include <cmath>
#include <limits>

#include "vk/check.h"

namespace gt::vk {

void SpecConstants::set(uint32_t id, uint32_t value) {
    for (const VkSpecializationMapEntry& e : entries_)
        if (e.constantID == id) {
            data_[e.offset / 4] = value;
            return;
        }
    entries_.push_back({id, uint32_t(data_.size() * 4), 4});
    data_.push_back(value);
}

VkSpecializationInfo SpecConstants::info() const {
    return {uint32_t(entries_.size()), entries_.data(), data_.size() * 4, data_.data()};
}

std::vector<uint32_t> SpecConstants::key() const {
    std::vector<uint32_t> k;
    for (const VkSpecializationMapEntry& e : entries_) {
        k.push_back(e.constantID);
        k.push_back(data_[e.offset / 4]);
    }
    return k;
}

UniqueShaderModule createShaderModule(const Context& ctx, const uint32_t* code, size_t bytes) {
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    ci.codeSize = bytes;
    ci.pCode = code;
    VkShaderModule m;
    VK_CHECK(vkCreateShaderModule(ctx.device(), &ci, nullptr, &m));
    return UniqueShaderModule(ctx.device(), m);
}

UniquePipeline createComputePipeline(const Context& ctx, VkPipelineLayout layout, VkShaderModule module,
                                     const SpecConstants& spec) {
    const VkSpecializationInfo si = spec.info();
    VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    ci.stage.module = module;
    ci.stage.pName = "main";
    ci.stage.pSpecializationInfo = &si;
    ci.layout = layout;
    if (ctx.pipelineStatsSupported()) ci.flags |= VK_PIPELINE_CREATE_CAPTURE_STATISTICS_BIT_KHR;
    VkPipeline p;
    VK_CHECK(vkCreateComputePipelines(ctx.device(), VK_NULL_HANDLE, 1, &ci, nullptr, &p));
    return UniquePipeline(ctx.device(), p);
}

std::string pipelineStatistics(const Context& ctx, VkPipeline pipeline) {
    if (!ctx.pipelineStatsSupported()) return {};
    auto getProps = reinterpret_cast<PFN_vkGetPipelineExecutablePropertiesKHR>(
        vkGetDeviceProcAddr(ctx.device(), "vkGetPipelineExecutablePropertiesKHR"));
    auto getStats = reinterpret_cast<PFN_vkGetPipelineExecutableStatisticsKHR>(
        vkGetDeviceProcAddr(ctx.device(), "vkGetPipelineExecutableStatisticsKHR"));
    if (!getProps || !getStats) return {};
    VkPipelineInfoKHR pi{VK_STRUCTURE_TYPE_PIPELINE_INFO_KHR};
    pi.pipeline = pipeline;
    uint32_t n = 0;
    if (getProps(ctx.device(), &pi, &n, nullptr) != VK_SUCCESS) return {};
    std::vector<VkPipelineExecutablePropertiesKHR> props(n, {VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_PROPERTIES_KHR});
    getProps(ctx.device(), &pi, &n, props.data());
    std::string out;
    for (uint32_t e = 0; e < n; ++e) {
        VkPipelineExecutableInfoKHR ei{VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_INFO_KHR};
        ei.pipeline = pipeline;
        ei.executableIndex = e;
        uint32_t m = 0;
        if (getStats(ctx.device(), &ei, &m, nullptr) != VK_SUCCESS) continue;
        std::vector<VkPipelineExecutableStatisticKHR> st(m, {VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_STATISTIC_KHR});
        getStats(ctx.device(), &ei, &m, st.data());
        for (const auto& s : st) {
            std::string name = s.name, value;
            for (char& c : name) if (c == ' ') c = '_';
            switch (s.format) {
            case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_BOOL32_KHR: value = s.value.b32 ? "true" : "false"; break;
            case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_INT64_KHR: value = std::to_string(s.value.i64); break;
            case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_UINT64_KHR: value = std::to_string(s.value.u64); break;
            case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_FLOAT64_KHR: value = std::to_string(s.value.f64); break;
            default: continue;
            }
            out += (out.empty() ? "" : " ") + name + "=" + value;
        }
    }
    return out;
}

GpuTimer::GpuTimer(const Context& ctx, uint32_t slots) : ctx_(&ctx), slots_(slots) {
    VkQueryPoolCreateInfo ci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    ci.queryType = VK_QUERY_TYPE_TIMESTAMP;
    ci.queryCount = 2 * slots;
    VkQueryPool p;
    VK_CHECK(vkCreateQueryPool(ctx.device(), &ci, nullptr, &p));
    pool_ = UniqueQueryPool(ctx.device(), p);
}

void GpuTimer::begin(VkCommandBuffer cmd, uint32_t slot) const {
    vkCmdResetQueryPool(cmd, pool_.get(), 2 * slot, 2);
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, pool_.get(), 2 * slot);
}

void GpuTimer::end(VkCommandBuffer cmd, uint32_t slot) const {
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool_.get(), 2 * slot + 1);
}

double GpuTimer::milliseconds(uint32_t slot, bool wait) const {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (!ctx_->timestampsSupported() || slot >= slots_) return nan;
    uint64_t ts[2] = {0, 0};
    const VkResult r = vkGetQueryPoolResults(ctx_->device(), pool_.get(), 2 * slot, 2, sizeof(ts), ts, sizeof(uint64_t),
                                             VK_QUERY_RESULT_64_BIT | (wait ? VK_QUERY_RESULT_WAIT_BIT : 0));
    if (r == VK_NOT_READY) return nan;
    VK_CHECK(r);
    const uint32_t bits = ctx_->timestampValidBits();
    const uint64_t mask = bits >= 64 ? ~0ull : ((1ull << bits) - 1);
    const uint64_t ticks = (ts[1] - ts[0]) & mask;
    return double(ticks) * double(ctx_->limits().timestampPeriod) * 1e-6;
}

}  // namespace gt::vk
