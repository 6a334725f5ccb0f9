#pragma once
// The one text form of a double in vsnet's outputs (effective_scenario.yaml,
// result.json, trace.csv, path.csv, curve.csv, messages): the shortest text
// that reads back as exactly the same double ("0.05", not
// "0.050000000000000003"). Header-only and in common/, below every module,
// so that any of them (and a plugin) can use it without linking anything.

#include <charconv>
#include <cmath>
#include <string>

namespace vsnet {

/// Appends the shortest round-trip text of `x` ("inf", "-inf", "nan" for
/// non-finite values) to `out`; no temporary string, for the trace's rows.
inline void append_double(std::string& out, double x) {
  char buf[32];  // the longest shortest form, "-2.2250738585072014e-308", is 24
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  (void)ec;      // 32 characters always suffice for a double
  out.append(buf, end);
}

/// The shortest text that reads back as exactly `x`.
inline std::string format_double(double x) {
  std::string out;
  append_double(out, x);
  return out;
}

/// A plugin parameter's number as a scenario writes it: a whole number as an
/// integer ("100000", not the shorter "1e+05"), so that an Integer parameter
/// can read it; anything else as format_double() writes it.
inline std::string format_param_number(double x) {
  const bool whole = std::trunc(x) == x && std::abs(x) < 9e15 && !(x == 0 && std::signbit(x));
  return whole ? std::to_string(static_cast<long long>(x)) : format_double(x);
}

}  // namespace vsnet
