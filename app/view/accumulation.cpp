#include "view/accumulation.h"

namespace gt::app {

uint32_t Accumulation::next(const Camera& camera, const TraceOptions& options, VkExtent2D extent) {
    if (!options.accumulate) {
        last_.reset();
        frames_ = 0;
        return 0;
    }
    const View v{camera, options, extent.width, extent.height};
    const uint32_t before = last_ && *last_ == v ? frames_ : 0;
    last_ = v;
    frames_ = before + 1 > before ? before + 1 : before;  // saturating
    return before;
}

}  // namespace gt::app
