// trace.csv as vsnet check reads it.
#include "fuzz_input.h"
#include "vsnet/runner/trace_writer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::as_file(data, size, ".trace.csv");
  try {
    vsnet::read_trace(path);
  } catch (const vsnet::TraceError&) {
  }
  return 0;
}
