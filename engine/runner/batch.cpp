#include "vsnet/runner/batch.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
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

std::string get(const FlatJson& json, const std::string& key) {
  auto it = json.find(key);
  return it == json.end() || it->second.type == JsonScalar::Type::Null ? "" : it->second.text;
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
  row.status = get(json, "status");
  row.message = get(json, "message");
  row.success = get(json, "success") == "true";
  row.time_to_goal_s = get(json, "time_to_goal_s");
  row.cross_track_max_m = get(json, "cross_track_error_m.max");
  row.cross_track_rms_m = get(json, "cross_track_error_m.rms");
  row.min_clearance_m = get(json, "min_clearance_m");
  row.min_clearance_link = get(json, "min_clearance_link");
  row.joint_limit_margin_min_rad = get(json, "joint_limit_margin_min_rad");
  int contacts = 0;
  while (json.count("contacts[" + std::to_string(contacts) + "].link")) ++contacts;
  row.contacts = std::to_string(contacts);
  long long violations = 0;
  for (const char* k : {"position", "velocity", "acceleration", "jerk"}) {
    const std::string v = get(json, std::string("limit_violations.") + k);
    if (!v.empty()) violations += std::stoll(v);
  }
  row.limit_violations = std::to_string(violations);
  row.controller_us_median = get(json, "timing.controller_us.median");
  row.controller_us_p99 = get(json, "timing.controller_us.p99");
  row.wall_s = get(json, "timing.wall_s");
  return row;
}

std::vector<std::string> results_csv_header() {
  return {"scenario", "variant", "status", "success", "exit_code", "time_to_goal_s",
          "cross_track_max_m", "cross_track_rms_m", "min_clearance_m", "min_clearance_link",
          "joint_limit_margin_min_rad", "contacts", "limit_violations", "controller_us_median",
          "controller_us_p99", "wall_s", "message", "result_path"};
}

std::string results_csv_line(const CaseRow& r) {
  const std::vector<std::string> fields = {
      r.scenario, r.variant, r.status, r.success ? "true" : "false", std::to_string(r.exit_code),
      r.time_to_goal_s, r.cross_track_max_m, r.cross_track_rms_m, r.min_clearance_m,
      r.min_clearance_link, r.joint_limit_margin_min_rad, r.contacts, r.limit_violations,
      r.controller_us_median, r.controller_us_p99, r.wall_s, r.message, r.result_path};
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + csv_field(fields[i]);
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
    if (!out) throw std::runtime_error(path + ": cannot write");
  }
  std::filesystem::rename(tmp, path);
}

std::vector<CaseRow> read_results_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) throw ResultsFileError(path + ":1: empty file");
  const std::vector<std::string> header = parse_csv_line(line);
  if (header != results_csv_header()) throw ResultsFileError(path + ":1: not a vsnet results.csv header");
  std::vector<CaseRow> rows;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const auto f = parse_csv_line(line);
    check_results_row(header, f, path, line_no);  // exit 2 with file:line:column (results_check.h)
    CaseRow r;
    r.scenario = f[0];
    r.variant = f[1];
    r.status = f[2];
    r.success = f[3] == "true";
    r.exit_code = std::stoi(f[4]);
    r.time_to_goal_s = f[5];
    r.cross_track_max_m = f[6];
    r.cross_track_rms_m = f[7];
    r.min_clearance_m = f[8];
    r.min_clearance_link = f[9];
    r.joint_limit_margin_min_rad = f[10];
    r.contacts = f[11];
    r.limit_violations = f[12];
    r.controller_us_median = f[13];
    r.controller_us_p99 = f[14];
    r.wall_s = f[15];
    r.message = f[16];
    r.result_path = f[17];
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string format_table(const std::vector<CaseRow>& rows) {
  auto num = [](const std::string& s, double scale, int precision) -> std::string {
    if (s.empty()) return "-";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", precision, std::stod(s) * scale);
    return buf;
  };
  std::vector<std::vector<std::string>> cells = {{"scenario", "variant", "status", "success",
                                                  "time_s", "xtrack_max_mm", "clearance_mm",
                                                  "jl_margin_rad", "ctrl_us_med"}};
  for (const auto& r : rows)
    cells.push_back({r.scenario, r.variant, r.status, r.success ? "yes" : "no", num(r.time_to_goal_s, 1, 3),
                     num(r.cross_track_max_m, 1e3, 1), num(r.min_clearance_m, 1e3, 1),
                     num(r.joint_limit_margin_min_rad, 1, 3), num(r.controller_us_median, 1, 2)});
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
