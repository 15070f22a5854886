#include "vk/context.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "vk/check.h"

namespace gt::vk {

const char* resultName(VkResult r) {
    switch (r) {
#define GT_CASE(x) case x: return #x;
        GT_CASE(VK_SUCCESS) GT_CASE(VK_NOT_READY) GT_CASE(VK_TIMEOUT) GT_CASE(VK_INCOMPLETE)
        GT_CASE(VK_ERROR_OUT_OF_HOST_MEMORY) GT_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        GT_CASE(VK_ERROR_INITIALIZATION_FAILED) GT_CASE(VK_ERROR_DEVICE_LOST)
        GT_CASE(VK_ERROR_MEMORY_MAP_FAILED) GT_CASE(VK_ERROR_LAYER_NOT_PRESENT)
        GT_CASE(VK_ERROR_EXTENSION_NOT_PRESENT) GT_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
        GT_CASE(VK_ERROR_INCOMPATIBLE_DRIVER) GT_CASE(VK_ERROR_TOO_MANY_OBJECTS)
        GT_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED) GT_CASE(VK_ERROR_FRAGMENTED_POOL)
        GT_CASE(VK_ERROR_OUT_OF_POOL_MEMORY) GT_CASE(VK_ERROR_SURFACE_LOST_KHR)
        GT_CASE(VK_SUBOPTIMAL_KHR) GT_CASE(VK_ERROR_OUT_OF_DATE_KHR)
#undef GT_CASE
        default: return "VK_ERROR_(unknown)";
    }
}

void throwVkError(VkResult r, const char* call, const char* file, int line) {
    std::string msg = std::string("Vulkan call failed: ") + call + " returned " + resultName(r) +
                      " (" + file + ":" + std::to_string(line) + ")";
    if (r == VK_ERROR_DEVICE_LOST) msg += ": the GPU device was lost (driver reset or a hung shader)";
    if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY) msg += ": out of GPU memory";
    throw Error(msg);
}

VKAPI_ATTR VkBool32 VKAPI_CALL Context::debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                      VkDebugUtilsMessageTypeFlagsEXT,
                                                      const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                      void* user) {
    auto* self = static_cast<Context*>(user);
    const bool error = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    if (error) self->validationErrors_++;
    else self->validationWarnings_++;
    std::fprintf(stderr, "[validation %s] %s\n", error ? "ERROR" : "warning",
                 data && data->pMessage ? data->pMessage : "");
    return VK_FALSE;
}

namespace {

bool hasLayer(const char* name) {
    uint32_t n = 0;
    vkEnumerateInstanceLayerProperties(&n, nullptr);
    std::vector<VkLayerProperties> layers(n);
    vkEnumerateInstanceLayerProperties(&n, layers.data());
    return std::any_of(layers.begin(), layers.end(),
                       [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

bool hasDeviceExtension(VkPhysicalDevice pd, const char* name) {
    uint32_t n = 0;
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr);
    std::vector<VkExtensionProperties> exts(n);
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, exts.data());
    return std::any_of(exts.begin(), exts.end(),
                       [&](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, name) == 0; });
}

int typeRank(VkPhysicalDeviceType t) {
    switch (t) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
        default: return 0;
    }
}

const char* typeName(VkPhysicalDeviceType t) {
    switch (t) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
        default: return "other";
    }
}

// The queue family to use: compute, preferably with graphics; when presentSupport is set, one
// with compute, graphics and presentation or none (-1).
int chooseQueueFamily(VkInstance instance, VkPhysicalDevice pd,
                      const std::function<bool(VkInstance, VkPhysicalDevice, uint32_t)>& presentSupport) {
    uint32_t qn = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &qn, nullptr);
    std::vector<VkQueueFamilyProperties> qfs(qn);
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &qn, qfs.data());
    int family = -1;
    for (uint32_t i = 0; i < qn; ++i) {
        const bool compute = qfs[i].queueFlags & VK_QUEUE_COMPUTE_BIT;
        const bool graphics = qfs[i].queueFlags & VK_QUEUE_GRAPHICS_BIT;
        if (!compute) continue;
        if (presentSupport) {
            if (graphics && presentSupport(instance, pd, i)) return int(i);
            continue;
        }
        if (family < 0 || (graphics && !(qfs[family].queueFlags & VK_QUEUE_GRAPHICS_BIT))) family = int(i);
    }
    return family;
}

VkInstance createInstance(bool validation, const std::vector<const char*>& extraExts) {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "gridtrace";
    app.apiVersion = VK_API_VERSION_1_1;
    std::vector<const char*> exts = extraExts;
    std::vector<const char*> layers;
    if (validation) {
        layers.push_back("VK_LAYER_KHRONOS_validation");
        exts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }
    VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ci.pApplicationInfo = &app;
    ci.enabledLayerCount = uint32_t(layers.size());
    ci.ppEnabledLayerNames = layers.data();
    ci.enabledExtensionCount = uint32_t(exts.size());
    ci.ppEnabledExtensionNames = exts.data();
    VkInstance inst = VK_NULL_HANDLE;
    VkResult r = vkCreateInstance(&ci, nullptr, &inst);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
        throw Error("no Vulkan driver found (install mesa-vulkan-drivers for lavapipe, or a GPU driver)");
    VK_CHECK(r);
    return inst;
}

}  // namespace

std::vector<DeviceInfo> Context::listDevices() {
    VkInstance inst = createInstance(false, {});
    uint32_t n = 0;
    vkEnumeratePhysicalDevices(inst, &n, nullptr);
    std::vector<VkPhysicalDevice> pds(n);
    vkEnumeratePhysicalDevices(inst, &n, pds.data());
    std::vector<DeviceInfo> out;
    for (uint32_t i = 0; i < n; ++i) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(pds[i], &p);
        out.push_back({i, p.deviceName, p.deviceType, p.apiVersion, p.driverVersion});
    }
    vkDestroyInstance(inst, nullptr);
    return out;
}

// Construction, in order: the instance (with validation and the counting messenger), the
// physical device, what it reports (driver, compute units), the logical device and its queue,
// a command pool.
Context::Context(const ContextOptions& options) {
    createInstanceAndMessenger(options);
    choosePhysicalDevice(options);
    queryDeviceInfo();
    createDevice(options);
    pool_ = createCommandPool(*this);
    if (!options.quiet) {
        std::printf("device: %s (%s, Vulkan %u.%u.%u%s%s%s)\n", props_.deviceName, typeName(props_.deviceType),
                    VK_API_VERSION_MAJOR(props_.apiVersion), VK_API_VERSION_MINOR(props_.apiVersion),
                    VK_API_VERSION_PATCH(props_.apiVersion), driver_.empty() ? "" : (", driver " + driver_).c_str(),
                    computeUnits_ ? (", " + std::to_string(computeUnits_) + " compute units").c_str() : "",
                    validation_ ? ", validation on" : "");
    }
}

// Instance, validation layers and the counting debug messenger.
void Context::createInstanceAndMessenger(const ContextOptions& options) {
    validation_ = options.validation;
    if (const char* env = std::getenv("GT_VALIDATION"); env && std::strcmp(env, "1") == 0) validation_ = true;
    if (validation_ && !hasLayer("VK_LAYER_KHRONOS_validation"))
        throw Error("validation requested but VK_LAYER_KHRONOS_validation is not installed "
                    "(apt-get install vulkan-validationlayers)");
    instance_ = createInstance(validation_, options.instanceExtensions);
    if (validation_) {
        VkDebugUtilsMessengerCreateInfoEXT mi{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
        mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                             VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
        mi.pfnUserCallback = &Context::debugCallback;
        mi.pUserData = this;
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
        if (create) VK_CHECK(create(instance_, &mi, nullptr, &messenger_));
    }
}

// Physical device: by index, by name substring, or the best type; with a window, only devices
// with a queue family that can compute, draw and present.
void Context::choosePhysicalDevice(const ContextOptions& options) {
    uint32_t n = 0;
    vkEnumeratePhysicalDevices(instance_, &n, nullptr);
    std::vector<VkPhysicalDevice> pds(n);
    vkEnumeratePhysicalDevices(instance_, &n, pds.data());
    if (n == 0) throw Error("no Vulkan physical device found (is mesa-vulkan-drivers installed?)");
    std::vector<VkPhysicalDeviceProperties> props(n);
    for (uint32_t i = 0; i < n; ++i) vkGetPhysicalDeviceProperties(pds[i], &props[i]);
    auto queueFamilyFor = [&](VkPhysicalDevice pd) { return chooseQueueFamily(instance_, pd, options.presentSupport); };
    int chosen = -1;
    const std::string& want = options.device;
    if (!want.empty()) {
        const bool numeric = std::all_of(want.begin(), want.end(), ::isdigit);
        for (uint32_t i = 0; i < n && chosen < 0; ++i)
            if (numeric ? std::stoul(want) == i : std::string(props[i].deviceName).find(want) != std::string::npos)
                chosen = int(i);
        if (chosen < 0) {
            std::string list;
            for (uint32_t i = 0; i < n; ++i) list += "\n  " + std::to_string(i) + ": " + props[i].deviceName;
            throw Error("--device " + want + ": no such Vulkan device; available:" + list);
        }
        if (options.presentSupport && queueFamilyFor(pds[chosen]) < 0)
            throw Error(std::string("--device ") + want + ": " + props[chosen].deviceName +
                        " has no queue that can compute, draw and present to the window");
    } else {
        for (uint32_t i = 0; i < n; ++i) {
            if (options.presentSupport && queueFamilyFor(pds[i]) < 0) continue;
            if (chosen < 0 || typeRank(props[i].deviceType) > typeRank(props[chosen].deviceType)) chosen = int(i);
        }
        if (chosen < 0) throw Error("no Vulkan device can present to the window (none has a queue that can compute, "
                                    "draw and present)");
    }
    physical_ = pds[chosen];
    props_ = props[chosen];
    info_ = {uint32_t(chosen), props_.deviceName, props_.deviceType, props_.apiVersion, props_.driverVersion};
    vkGetPhysicalDeviceMemoryProperties(physical_, &memProps_);
    queryBufferLimits();
}

namespace {

// GT_DEVICE_LIMITS: "key=value" pairs separated by commas (keys storage_range, allocation,
// heap in bytes, texel_elements in texels); a malformed entry is an error, so a test cannot pass with its override ignored.
void applyLimitOverrides(Context::BufferLimits& l) {
    const char* env = std::getenv("GT_DEVICE_LIMITS");
    if (!env || !*env) return;
    std::string spec = env;
    size_t pos = 0;
    while (pos < spec.size()) {
        const size_t end = std::min(spec.find(',', pos), spec.size());
        const std::string item = spec.substr(pos, end - pos);
        const size_t eq = item.find('=');
        char* tail = nullptr;
        const unsigned long long v = eq == std::string::npos ? 0 : std::strtoull(item.c_str() + eq + 1, &tail, 10);
        const std::string key = item.substr(0, eq);
        uint64_t* field = key == "storage_range" ? &l.storageRange : key == "allocation" ? &l.allocation
                          : key == "heap"           ? &l.deviceLocalHeap
                          : key == "texel_elements" ? &l.texelElements : nullptr;
        if (!field || !tail || *tail != '\0' || v == 0)
            throw Error("GT_DEVICE_LIMITS: bad entry '" + item + "' (want storage_range=, allocation= or heap= bytes, or texel_elements=)");
        *field = std::min<uint64_t>(*field, v);
        pos = end + 1;
    }
}

}  // namespace

void Context::queryBufferLimits() {
    bufferLimits_.storageRange = props_.limits.maxStorageBufferRange;
    bufferLimits_.texelElements = props_.limits.maxTexelBufferElements;
    bufferLimits_.allocation = uint64_t(1) << 32;
    if (props_.apiVersion >= VK_API_VERSION_1_1) {
        VkPhysicalDeviceMaintenance3Properties m3{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES};
        VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
        p2.pNext = &m3;
        vkGetPhysicalDeviceProperties2(physical_, &p2);
        bufferLimits_.allocation = m3.maxMemoryAllocationSize;
    }
    for (uint32_t i = 0; i < memProps_.memoryHeapCount; ++i)
        if (memProps_.memoryHeaps[i].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
            bufferLimits_.deviceLocalHeap = std::max<uint64_t>(bufferLimits_.deviceLocalHeap, memProps_.memoryHeaps[i].size);
    applyLimitOverrides(bufferLimits_);
    props_.limits.maxStorageBufferRange = uint32_t(std::min<uint64_t>(bufferLimits_.storageRange, UINT32_MAX));
    props_.limits.maxTexelBufferElements = uint32_t(std::min<uint64_t>(bufferLimits_.texelElements, UINT32_MAX));
}

// What the device reports: the driver's name and version text (e.g. "llvmpipe Mesa 22.3.6
// (LLVM 15.0.6)") and its compute units (NVIDIA reports SMs; a CPU device runs one thread per core).
void Context::queryDeviceInfo() {
    if (hasDeviceExtension(physical_, VK_KHR_DRIVER_PROPERTIES_EXTENSION_NAME)) {
        VkPhysicalDeviceDriverPropertiesKHR dp{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES_KHR};
        VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
        p2.pNext = &dp;
        vkGetPhysicalDeviceProperties2(physical_, &p2);
        driver_ = std::string(dp.driverName) + " " + dp.driverInfo;
    }

    if (hasDeviceExtension(physical_, VK_NV_SHADER_SM_BUILTINS_EXTENSION_NAME)) {
        VkPhysicalDeviceShaderSMBuiltinsPropertiesNV sm{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_SM_BUILTINS_PROPERTIES_NV};
        VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
        p2.pNext = &sm;
        vkGetPhysicalDeviceProperties2(physical_, &p2);
        computeUnits_ = sm.shaderSMCount;
        warpsPerUnit_ = sm.shaderWarpsPerSM;
    } else if (isCpu()) {
        computeUnits_ = std::max(1u, std::thread::hardware_concurrency());
    }
}

// One queue family with compute (preferring one that also has graphics; with a window, one
// that also presents), the logical device with the extensions asked for, and pipeline
// statistics where the driver offers them.
void Context::createDevice(const ContextOptions& options) {
    std::vector<const char*> devExts = options.deviceExtensions;
    const int family = chooseQueueFamily(instance_, physical_, options.presentSupport);
    if (family < 0) throw Error(std::string("device ") + props_.deviceName + " has no compute queue");
    uint32_t qn = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &qn, nullptr);
    std::vector<VkQueueFamilyProperties> qfs(qn);
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &qn, qfs.data());
    queueFamily_ = uint32_t(family);
    timestampValidBits_ = qfs[family].timestampValidBits;

    float priority = 1.0f;
    VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qci.queueFamilyIndex = queueFamily_;
    qci.queueCount = 1;
    qci.pQueuePriorities = &priority;
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    // Pipeline statistics where the driver offers them (NVIDIA, RADV): bench prints registers etc.
    VkPhysicalDevicePipelineExecutablePropertiesFeaturesKHR pef{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PIPELINE_EXECUTABLE_PROPERTIES_FEATURES_KHR};
    if (hasDeviceExtension(physical_, VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME)) {
        VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
        f2.pNext = &pef;
        vkGetPhysicalDeviceFeatures2(physical_, &f2);
        if (pef.pipelineExecutableInfo) {
            devExts.push_back(VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME);
            pef.pNext = nullptr;
            dci.pNext = &pef;
            pipelineStats_ = true;
        }
    }
    dci.enabledExtensionCount = uint32_t(devExts.size());
    dci.ppEnabledExtensionNames = devExts.data();
    VK_CHECK(vkCreateDevice(physical_, &dci, nullptr, &device_));
    vkGetDeviceQueue(device_, queueFamily_, 0, &queue_);
}

Context::~Context() {
    if (device_) {
        vkDeviceWaitIdle(device_);
        pool_.reset();
        vkDestroyDevice(device_, nullptr);
    }
    if (messenger_) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(instance_, messenger_, nullptr);
    }
    if (instance_) vkDestroyInstance(instance_, nullptr);
}

uint32_t Context::findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required,
                                 VkMemoryPropertyFlags preferred) const {
    int best = -1;
    for (uint32_t i = 0; i < memProps_.memoryTypeCount; ++i) {
        const VkMemoryPropertyFlags f = memProps_.memoryTypes[i].propertyFlags;
        if (!(typeBits & (1u << i)) || (f & required) != required) continue;
        if (best < 0 || ((f & preferred) == preferred && (memProps_.memoryTypes[best].propertyFlags & preferred) != preferred))
            best = int(i);
    }
    if (best < 0) throw Error("no Vulkan memory type with the required properties on " + info_.name);
    return uint32_t(best);
}

namespace {

// What a lost device or a fence that never signals means, for the message.
[[noreturn]] void throwGpuFailure(VkResult r, const std::string& what, const std::string& device, const char* call) {
    if (r == VK_ERROR_DEVICE_LOST)
        throw Error(what + ": the GPU was lost (VK_ERROR_DEVICE_LOST from " + call + ") on " + device +
                    ": the driver reset the device, most likely after a shader that ran too long or faulted; "
                    "try a smaller image (--res) or scene");
    if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY)
        throw Error(what + ": out of memory (" + std::string(resultName(r)) + " from " + call + ") on " + device);
    throw Error(what + ": " + call + " failed with " + resultName(r) + " on " + device);
}

}  // namespace

void Context::waitFence(VkFence fence, const char* what) const {
    // Generous timeout: a software rasterizer on two cores can take a while on big frames.
    const uint64_t seconds = waitTimeoutSeconds();
    VkResult r = vkWaitForFences(device_, 1, &fence, VK_TRUE, seconds * 1000000000ull);
    if (r == VK_TIMEOUT) {
        // The work may still be running: nothing it uses may be destroyed, and waiting for it
        // could last forever, so no destructor may run. Report and end the process here.
        std::fprintf(stderr, "%s: error: %s: the GPU did not finish within %llu s on %s, a likely hang "
                     "(GT_GPU_TIMEOUT_S sets the wait)\n", program_invocation_short_name, what,
                     (unsigned long long)seconds, info_.name.c_str());
        std::fflush(nullptr);
        std::_Exit(1);
    }
    if (r != VK_SUCCESS) throwGpuFailure(r, what, info_.name, "vkWaitForFences");
}

void Context::submit(const VkSubmitInfo& info, VkFence fence, const char* what) const {
    const VkResult r = vkQueueSubmit(queue_, 1, &info, fence);
    if (r != VK_SUCCESS) throwGpuFailure(r, what, info_.name, "vkQueueSubmit");
}

uint64_t Context::waitTimeoutSeconds() {
    const char* env = std::getenv("GT_GPU_TIMEOUT_S");
    const unsigned long long v = env ? std::strtoull(env, nullptr, 10) : 0;
    return v > 0 ? v : 600;
}

void Context::submitAndWait(const std::function<void(VkCommandBuffer)>& record) const {
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = pool_.get();
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    VkCommandBuffer cmd;
    VK_CHECK(vkAllocateCommandBuffers(device_, &ai, &cmd));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd, &bi));
    record(cmd);
    VK_CHECK(vkEndCommandBuffer(cmd));
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence f;
    VK_CHECK(vkCreateFence(device_, &fci, nullptr, &f));
    UniqueFence fence(device_, f);
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    submit(si, fence.get(), "one-shot submission (upload or readback)");
    waitFence(fence.get(), "one-shot submission (upload or readback)");
    vkFreeCommandBuffers(device_, pool_.get(), 1, &cmd);
}

UniqueCommandPool createCommandPool(const Context& ctx) {
    VkCommandPoolCreateInfo ci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    ci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    ci.queueFamilyIndex = ctx.queueFamily();
    VkCommandPool pool;
    VK_CHECK(vkCreateCommandPool(ctx.device(), &ci, nullptr, &pool));
    return UniqueCommandPool(ctx.device(), pool);
}

void allocateCommandBuffers(const Context& ctx, VkCommandPool pool, uint32_t count, VkCommandBuffer* out) {
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = pool;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = count;
    VK_CHECK(vkAllocateCommandBuffers(ctx.device(), &ai, out));
}

}  // namespace gt::vk
