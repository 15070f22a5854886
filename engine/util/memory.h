#pragma once
// The machine's memory, for the default absolute limit of the grid builds
// (GridBuildOptions / AdaptiveBuildOptions::maxBuildBytes).
#include <cstdint>
#include <string>

namespace gt {

// MemAvailable of /proc/meminfo in bytes (0 where it cannot be read).
uint64_t availableMemoryBytes();
// The same from the text of /proc/meminfo ("MemAvailable:  24202152 kB"); 0 if absent.
uint64_t parseMemAvailable(const std::string& meminfo);
// Half of availableMemoryBytes(): what a build may take and still leave the renderer, the
// driver and the rest of the system their share. 0 (no limit) where the memory is unknown.
uint64_t defaultBuildByteLimit();

}  // namespace gt
