// libFuzzer program for urplan::fuzz::FuzzSecondary (tests/fuzz/targets.h).
#include "tests/fuzz/targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return urplan::fuzz::FuzzSecondary(data, size);
}
