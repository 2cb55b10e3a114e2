// The StatusFlag bits in words, for people: "at_rest, mag_rejected" (the names of the table in
// docs/formats.md), "ok" for 0.
#pragma once

#include <cstdint>
#include <string>

namespace imutrack {

std::string status_names(std::uint32_t status);

}  // namespace imutrack
