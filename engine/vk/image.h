#pragma once
// 2D images: the renderer's colour output (storage, then transfer source) and copies of an
// image's pixels to the host.
#include <cstdint>
#include <string>

#include "vk/context.h"
#include "vk/handle.h"

namespace gt::vk {

struct Image {
    UniqueImage image;
    UniqueMemory memory;
    UniqueImageView view;  // the storage view (its format may differ from the image's)
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkExtent2D extent{0, 0};
    VkImage get() const { return image.get(); }
};

// A device-local 2D image of `format` with `usage`, and a view of `viewFormat` (the image is
// made mutable when the two differ; they must be of one size class), moved to `layout` before
// it is returned. `what` names it in error messages.
Image createImage(const Context& ctx, uint32_t width, uint32_t height, VkFormat format, VkFormat viewFormat,
                  VkImageUsageFlags usage, VkImageLayout layout, const std::string& what);
// Copies the top-left width x height pixels of a 4-byte-per-pixel image in `layout` to dst
// (rows top to bottom, tightly packed). The writes being read must already be made available
// to transfer reads (a barrier in an earlier submission).
void readImage(const Context& ctx, VkImage image, VkImageLayout layout, uint32_t width, uint32_t height, void* dst);

}  // namespace gt::vk
