// result.json as compare and merge read it.
#include "fuzz_input.h"
#include "vsnet/runner/json_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    vsnet::parse_flat_json(fuzz::text(data, size));
  } catch (const std::runtime_error&) {
  }
  return 0;
}
