#include "vsnet/runner/batch.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <tuple>

#include "vsnet/runner/json_reader.h"
#include "vsnet/runner/results_check.h"
#include "vsnet/scenario/scenario.h"

namespace vsnet {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::stringstream ss(s);
  while (std::getline(ss, part, sep)) parts.push_back(part);
  return parts;
}

// RFC 4180: quote a field that holds a separator, a quote or a newline.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::vector<std::string> parse_csv_line(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}

std::string get(const FlatJson& json, std::string_view key) {
  auto it = json.find(std::string(key));
  return it == json.end() || it->second.type == JsonScalar::Type::Null ? "" : it->second.text;
}

// One column of results.csv: its header name, the CaseRow field it holds
// (text as written, a true/false flag or an integer) and the result.json key
// it is copied from ("": the batch computes it). The table below is the one
// definition of the file; writing and reading both walk it.
struct Column {
  std::string_view name;
  std::string CaseRow::*text = nullptr;
  bool CaseRow::*flag = nullptr;
  int CaseRow::*integer = nullptr;
  std::string_view json_key;
};

constexpr Column text_column(std::string_view name, std::string CaseRow::*field,
                             std::string_view json_key = "") {
  return {name, field, nullptr, nullptr, json_key};
}
constexpr Column flag_column(std::string_view name, bool CaseRow::*field,
                             std::string_view json_key) {
  return {name, nullptr, field, nullptr, json_key};
}
constexpr Column integer_column(std::string_view name, int CaseRow::*field) {
  return {name, nullptr, nullptr, field, ""};
}

constexpr Column kColumns[] = {
    text_column("scenario", &CaseRow::scenario),
    text_column("variant", &CaseRow::variant),
    text_column("status", &CaseRow::status, "status"),
    flag_column("success", &CaseRow::success, "success"),
    integer_column("exit_code", &CaseRow::exit_code),
    text_column("time_to_goal_s", &CaseRow::time_to_goal_s, "time_to_goal_s"),
    text_column("cross_track_max_m", &CaseRow::cross_track_max_m, "cross_track_error_m.max"),
    text_column("cross_track_rms_m", &CaseRow::cross_track_rms_m, "cross_track_error_m.rms"),
    text_column("min_clearance_m", &CaseRow::min_clearance_m, "min_clearance_m"),
    text_column("min_clearance_link", &CaseRow::min_clearance_link, "min_clearance_link"),
    text_column("joint_limit_margin_min_rad", &CaseRow::joint_limit_margin_min_rad,
                "joint_limit_margin_min_rad"),
    text_column("contacts", &CaseRow::contacts),
    text_column("limit_violations", &CaseRow::limit_violations),
    text_column("controller_us_median", &CaseRow::controller_us_median,
                "timing.controller_us.median"),
    text_column("controller_us_p99", &CaseRow::controller_us_p99, "timing.controller_us.p99"),
    text_column("wall_s", &CaseRow::wall_s, "timing.wall_s"),
    text_column("message", &CaseRow::message, "message"),
    text_column("result_path", &CaseRow::result_path),
    text_column("final_position_error_m", &CaseRow::final_position_error_m, "final_position_error_m"),
    text_column("final_orientation_error_rad", &CaseRow::final_orientation_error_rad,
                "final_orientation_error_rad"),
    text_column("why", &CaseRow::why, "why.summary"),
};

// The columns of the first results.csv (scenario .. result_path): a file
// with at least these, in this order, is one an older vsnet wrote.
constexpr std::size_t kFirstFormatColumns = 18;
static_assert(std::string_view(kColumns[kFirstFormatColumns - 1].name) == "result_path");

std::string cell(const CaseRow& row, const Column& column) {
  if (column.flag) return row.*column.flag ? "true" : "false";
  if (column.integer) return std::to_string(row.*column.integer);
  return row.*column.text;
}

// Sets the column's field from its text; "" for a malformed integer.
std::string set_cell(CaseRow& row, const Column& column, const std::string& text) {
  if (column.flag) {
    row.*column.flag = text == "true";
  } else if (column.integer) {
    try {
      row.*column.integer = std::stoi(text);
    } catch (const std::exception&) {
      return "expected an integer";
    }
  } else {
    row.*column.text = text;
  }
  return "";
}

}  // namespace

std::vector<BatchCase> enumerate_cases(const std::vector<std::string>& files, const std::string& variants,
                                       const std::string& out_dir) {
  const bool all = variants.empty() || variants == "all";
  const std::vector<std::string> wanted = all ? std::vector<std::string>{} : split(variants, ',');
  std::vector<bool> used(wanted.size(), false);
  std::vector<BatchCase> cases;
  for (const auto& file : files) {
    const Scenario base = load_scenario(file);
    std::vector<std::string> names = {"base"};
    names.insert(names.end(), base.variant_names.begin(), base.variant_names.end());
    for (const auto& name : names) {
      if (!all) {
        auto it = std::find(wanted.begin(), wanted.end(), name);
        if (it == wanted.end()) continue;
        used[it - wanted.begin()] = true;
      }
      // load each variant now, so a bad override fails before anything runs
      if (name != "base") load_scenario(file, name);
      cases.push_back({file, base.name, name, (std::filesystem::path(out_dir) / base.name / name).string()});
    }
  }
  for (std::size_t i = 0; i < wanted.size(); ++i)
    if (!used[i]) throw ScenarioError("--variants: no scenario has a variant named \"" + wanted[i] + "\"");
  return cases;
}

std::vector<BatchCase> select_shard(const std::vector<BatchCase>& cases, const std::string& spec) {
  int k = 0, n = 0;
  char extra = 0;
  if (std::sscanf(spec.c_str(), "%d/%d%c", &k, &n, &extra) != 2 || n < 1 || k < 1 || k > n)
    throw std::invalid_argument("--shard: expected K/N with 1 <= K <= N, got \"" + spec + "\"");
  std::vector<BatchCase> shard;
  for (std::size_t i = 0; i < cases.size(); ++i)
    if (static_cast<int>(i % static_cast<std::size_t>(n)) == k - 1) shard.push_back(cases[i]);
  return shard;
}

CaseRow row_from_result(const BatchCase& c, int exit_code, const std::string& error_message) {
  CaseRow row;
  row.scenario = c.scenario;
  row.variant = c.variant;
  row.exit_code = exit_code;
  const std::string path = (std::filesystem::path(c.out_dir) / "result.json").string();
  FlatJson json;
  try {
    if (!error_message.empty() || !std::filesystem::exists(path)) throw std::runtime_error("");
    json = read_flat_json(path);
  } catch (const std::exception& e) {
    row.status = "error";
    row.message = !error_message.empty() ? error_message
                  : std::string(e.what()).empty() ? "no result.json (exit code " + std::to_string(exit_code) + ")"
                                                  : e.what();
    return row;
  }
  row.result_path = path;
  for (const Column& column : kColumns)
    if (!column.json_key.empty()) set_cell(row, column, get(json, column.json_key));
  int contacts = 0;
  while (json.count("contacts[" + std::to_string(contacts) + "].link")) ++contacts;
  row.contacts = std::to_string(contacts);
  long long violations = 0;
  try {
    for (const char* k : {"position", "velocity", "acceleration", "jerk"}) {
      const std::string v = get(json, std::string("limit_violations.") + k);
      if (!v.empty()) violations += std::stoll(v);
    }
    row.limit_violations = std::to_string(violations);
    // the row as results.csv will hold it: a value the file's reader would
    // refuse (a hand-edited or corrupt result.json) makes this an error row
    std::vector<std::string> cells;
    for (const Column& column : kColumns) cells.push_back(cell(row, column));
    check_results_row(results_csv_header(), cells, path, 1);
  } catch (const std::exception& e) {
    CaseRow bad;
    bad.scenario = c.scenario;
    bad.variant = c.variant;
    bad.exit_code = exit_code;
    bad.status = "error";
    bad.message = std::string("unreadable result.json: ") + e.what();
    return bad;
  }
  return row;
}

int exit_code_of(const CaseRow& row) {
  if (row.success) return 0;
  // Simulation::end() starts a fault's message with "fault: " (result.h)
  return row.message.rfind("fault: ", 0) == 0 ? 3 : 1;
}

std::vector<std::string> results_csv_header() {
  std::vector<std::string> names;
  for (const Column& column : kColumns) names.emplace_back(column.name);
  return names;
}

std::string results_csv_line(const CaseRow& r) {
  std::string line;
  for (const Column& column : kColumns) {
    if (&column != &kColumns[0]) line += ',';
    line += csv_field(cell(r, column));
  }
  return line;
}

void write_results_csv(std::vector<CaseRow> rows, const std::string& path) {
  std::stable_sort(rows.begin(), rows.end(), [](const CaseRow& a, const CaseRow& b) {
    return std::tie(a.scenario, a.variant) < std::tie(b.scenario, b.variant);
  });
  // write beside, then rename: an interrupted write never leaves half a file
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    std::string header;
    for (const auto& h : results_csv_header()) header += (header.empty() ? "" : ",") + h;
    out << header << '\n';
    for (const auto& r : rows) out << results_csv_line(r) << '\n';
    // close() flushes: a full disk shows here, not in the destructor (which
    // would leave an empty file to rename over the good one)
    out.close();
    if (!out) {
      const std::string reason = std::strerror(errno);
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw std::runtime_error(path + ": cannot write (" + reason + "); the previous file is kept");
    }
  }
  std::filesystem::rename(tmp, path);
}

std::vector<CaseRow> read_results_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) throw ResultsFileError(path + ":1: empty file");
  const std::vector<std::string> header = parse_csv_line(line);
  const std::vector<std::string> current = results_csv_header();
  // an older vsnet's file: today's columns up to some later than result_path
  // (the first format's last), never reordered, only appended
  const bool older = header.size() >= kFirstFormatColumns && header.size() < current.size() &&
                     std::equal(header.begin(), header.end(), current.begin());
  if (header != current && !older) throw ResultsFileError(path + ":1: not a vsnet results.csv header");
  std::vector<CaseRow> rows;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const int first_line = line_no;
    // a quoted field may hold a newline (a message): the record goes on
    std::string more;
    while (std::count(line.begin(), line.end(), '"') % 2 == 1 && std::getline(in, more)) {
      ++line_no;
      line += '\n' + more;
    }
    const auto f = parse_csv_line(line);
    if (f.size() != header.size())
      throw ResultsFileError(path + ":" + std::to_string(first_line) + ": expected " +
                             std::to_string(header.size()) + " fields, got " + std::to_string(f.size()));
    CaseRow r;
    for (std::size_t i = 0; i < header.size(); ++i)
      if (const std::string error = set_cell(r, kColumns[i], f[i]); !error.empty())
        throw ResultsFileError(path + ":" + std::to_string(first_line) + ": " +
                               std::string(kColumns[i].name) + ": " + error);
    // the numeric text columns too: exit 2 with file:line:column (results_check.h)
    check_results_row(header, f, path, first_line);
    rows.push_back(std::move(r));
  }
  return rows;
}

namespace {

// The table's last column: the event that ended a failed run (its message)
// and what held it (result.json's why.summary), as the summary line says them.
std::string why_cell(const CaseRow& r) {
  if (r.success) return "-";
  std::string cell = r.message;
  if (!r.why.empty()) cell += (cell.empty() ? "" : "; ") + r.why;
  return cell.empty() ? "-" : cell;
}

}  // namespace

std::string format_table(const std::vector<CaseRow>& rows) {
  auto num = [](const std::string& s, double scale, int precision) -> std::string {
    if (s.empty()) return "-";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", precision, std::stod(s) * scale);
    return buf;
  };
  std::vector<std::vector<std::string>> cells = {{"scenario", "variant", "status", "success",
                                                  "time_s", "xtrack_max_mm", "clearance_mm",
                                                  "jl_margin_rad", "ctrl_us_med", "pos_err_mm",
                                                  "ori_err_rad", "why"}};
  for (const auto& r : rows)
    cells.push_back({r.scenario, r.variant, r.status, r.success ? "yes" : "no", num(r.time_to_goal_s, 1, 3),
                     num(r.cross_track_max_m, 1e3, 1), num(r.min_clearance_m, 1e3, 1),
                     num(r.joint_limit_margin_min_rad, 1, 3), num(r.controller_us_median, 1, 2),
                     num(r.final_position_error_m, 1e3, 2), num(r.final_orientation_error_rad, 1, 3),
                     why_cell(r)});
  std::vector<std::size_t> width(cells[0].size(), 0);
  for (const auto& row : cells)
    for (std::size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], row[i].size());
  std::string out;
  for (const auto& row : cells) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      out += row[i];
      if (i + 1 < row.size()) out += std::string(width[i] - row[i].size() + 2, ' ');
    }
    out += '\n';
  }
  return out;
}

}  // namespace vsnet
