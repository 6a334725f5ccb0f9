#include "vsnet/runner/results_check.h"

#include <charconv>
#include <cmath>
#include <string_view>

namespace vsnet {
namespace {

// Columns holding a number (empty when the run has none): every one of them
// goes through std::stod when the table is printed.
constexpr std::string_view kNumberColumns[] = {
    "time_to_goal_s", "cross_track_max_m", "cross_track_rms_m", "min_clearance_m",
    "joint_limit_margin_min_rad", "controller_us_median", "controller_us_p99", "wall_s",
    "final_position_error_m", "final_orientation_error_rad"};
constexpr std::string_view kCountColumns[] = {"exit_code", "contacts", "limit_violations"};

bool is_finite_number(std::string_view s) {
  double x = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  return ec == std::errc() && end == s.data() + s.size() && std::isfinite(x);
}

bool is_count(std::string_view s) {
  long long x = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  return ec == std::errc() && end == s.data() + s.size() && x > -1000 && x < (1LL << 53);
}

template <std::size_t N>
bool listed(const std::string_view (&names)[N], std::string_view name) {
  for (std::string_view n : names)
    if (n == name) return true;
  return false;
}

}  // namespace

void check_results_row(const std::vector<std::string>& header, const std::vector<std::string>& fields,
                       const std::string& path, int line_no) {
  const std::string at = path + ":" + std::to_string(line_no) + ": ";
  if (fields.size() != header.size())
    throw ResultsFileError(at + "expected " + std::to_string(header.size()) + " fields, got " +
                           std::to_string(fields.size()));
  for (std::size_t i = 0; i < header.size(); ++i) {
    const std::string& value = fields[i];
    const bool count = listed(kCountColumns, header[i]);
    // an error row has no contacts or violations: only exit_code is always there
    if (count && !is_count(value) && (header[i] == "exit_code" || !value.empty()))
      throw ResultsFileError(at + header[i] + ": expected an integer, got \"" + value + "\"");
    if (!count && listed(kNumberColumns, header[i]) && !value.empty() && !is_finite_number(value))
      throw ResultsFileError(at + header[i] + ": expected a number or nothing, got \"" + value + "\"");
  }
}

}  // namespace vsnet
