// libFuzzer target: FILE@INDEX pose references of the command line.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <iostream>

#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    posegeo::fuzz::run_pose_ref(text);
  } catch (const posegeo::UsageError&) {
  } catch (const posegeo::InputError&) {
  } catch (const std::exception& e) {
    std::cerr << "fuzz_pose_ref: unexpected exception: " << e.what() << "\n";
    std::abort();
  }
  return 0;
}
