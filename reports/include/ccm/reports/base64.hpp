#pragma once
// Standard base64 (RFC 4648, with padding): how the 3D viewer's binary arrays travel inside a
// script file, the one way a page opened from disk can read local data (browsers refuse
// fetch() and XMLHttpRequest on file:// URLs).
#include <cstdint>
#include <span>
#include <string>

namespace ccm::reports {

std::string base64(std::span<const std::uint8_t> bytes);

}  // namespace ccm::reports
