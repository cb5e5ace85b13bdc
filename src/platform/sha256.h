// SHA-256 digests (libmd, the BSD message digests), as lower-case hex: what the export header
// records of the scene, and what the verification stamp of a program is made of.
#pragma once

#include <string>
#include <string_view>

namespace urplan {

std::string Sha256Hex(std::string_view bytes);

// The digest of a file's bytes; throws InputError naming the file when it cannot be read.
std::string Sha256OfFile(const std::string& path);

}  // namespace urplan
