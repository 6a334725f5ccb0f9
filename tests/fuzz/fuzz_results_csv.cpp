// results.csv as merge and compare --resume read it, then print it.
#include "fuzz_input.h"
#include "vsnet/runner/batch.h"
#include "vsnet/runner/results_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::as_file(data, size, ".csv");
  try {
    vsnet::format_table(vsnet::read_results_csv(path));
  } catch (const vsnet::ResultsFileError&) {
  }
  return 0;
}
