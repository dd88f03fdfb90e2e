// libFuzzer target: the AMC reader against the CMU skeleton compiled in from
// fuzz/amc_skeleton.asf, or against a skeleton the input brings along
// ("ASF\n<asf>\nAMC\n<amc>", see harness.hpp), then the AMC writer round trip.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <iostream>

#include "harness.hpp"

namespace {

const posegeo::Skeleton& cmu_skeleton() {
  static const posegeo::Skeleton s = posegeo::parse_asf(
#include "amc_skeleton.inc"
      , "amc_skeleton.asf");
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)cmu_skeleton();  // a broken embedded skeleton fails here, not as a "finding"
  posegeo::fuzz::use_small_memory_limit();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    posegeo::fuzz::run_amc(text, cmu_skeleton());
  } catch (const posegeo::InputError&) {
  } catch (const std::exception& e) {
    std::cerr << "fuzz_amc: unexpected exception: " << e.what() << "\n";
    std::abort();
  }
  return 0;
}
