#pragma once
// The checks on a results.csv read back (vsnet merge, compare --resume): a
// corrupt or hand-edited file is bad input (exit 2) with file:line:column,
// not an exception from std::stod deep in the table printer (exit 3).

#include <string>
#include <vector>

#include "vsnet/runner/trace_writer.h"

namespace vsnet {

/// A results file that cannot be read: bad input (exit 2), like a bad trace.
class ResultsFileError : public TraceError {
 public:
  using TraceError::TraceError;
};

/// Checks one data row of a results.csv against its header: the field count,
/// exit_code an integer, contacts and limit_violations empty (an error row)
/// or integers, every other numeric column empty or a finite number. Throws ResultsFileError "PATH:LINE: COLUMN: ...".
void check_results_row(const std::vector<std::string>& header, const std::vector<std::string>& fields,
                       const std::string& path, int line_no);

}  // namespace vsnet
