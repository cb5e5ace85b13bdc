// Writing output files whole or not at all: into a temporary file beside the target, then
// renamed over it.
#pragma once

#include <string>

namespace urplan {

// Throws InputError naming the path when it cannot be written; leaves no partial file.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace urplan
