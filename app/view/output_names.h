#pragma once
// Names of the files the window writes: screenshots and recorded camera paths.
#include <string>

namespace gt::app {

// DIR/PREFIX-YYYYmmdd-HHMMSS.EXT for the local time now; PREFIX-YYYYmmdd-HHMMSS-2.EXT, -3, ...
// when that name is taken.
std::string timestampedPath(const std::string& dir, const std::string& prefix, const std::string& ext);

}  // namespace gt::app
