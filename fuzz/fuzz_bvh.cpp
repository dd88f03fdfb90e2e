// libFuzzer target: the BVH reader, joint positions and the BVH writer round trip.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <iostream>

#include "harness.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  posegeo::fuzz::use_small_memory_limit();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    posegeo::fuzz::run_bvh(text);
  } catch (const posegeo::InputError&) {
  } catch (const std::exception& e) {
    std::cerr << "fuzz_bvh: unexpected exception: " << e.what() << "\n";
    std::abort();
  }
  return 0;
}
