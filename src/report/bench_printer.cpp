#include "report/bench_printer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace shadelab::report {

namespace {

std::string cell(const Json& v) {
  if (v.is_null()) return "-";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number_float()) {
    const double x = v.get<double>();
    char buf[32];
    // Whole figures of 5 digits or more whole (a time of 12345 ms, not 1.234e+04).
    std::snprintf(buf, sizeof buf, std::fabs(x) >= 1e4 && std::fabs(x) < 1e15 ? "%.0f" : "%.4g", x);
    return buf;
  }
  return v.dump();
}

std::string quoted(const std::string& s) {
  std::string out(1, '"');
  for (char c : s) {
    if (c == '"') out.push_back('"');
    out.push_back(c);
  }
  out.push_back('"');
  return out;
}

}  // namespace

std::string benchText(const BenchDoc& doc) {
  std::string out;
  for (const std::string& n : doc.notes()) out += n + "\n";
  for (const BenchDoc::Layout& l : doc.layouts()) {
    std::vector<std::vector<std::string>> lines{l.columns};
    std::vector<bool> right(l.columns.size(), false);
    for (const Json& r : doc.rows()) {
      if (r.at("table") != l.table) continue;
      std::vector<std::string> line;
      for (size_t c = 0; c < l.columns.size(); ++c) {
        const Json v = r.contains(l.columns[c]) ? r.at(l.columns[c]) : Json();
        line.push_back(cell(v));
        if (v.is_number()) right[c] = true;
      }
      lines.push_back(std::move(line));
    }
    if (lines.size() == 1) continue;  // nothing measured for it (a part not asked for)
    std::vector<size_t> width(l.columns.size(), 0);
    for (const auto& line : lines)
      for (size_t c = 0; c < line.size(); ++c) width[c] = std::max(width[c], line[c].size());
    out += "\n" + l.title + "\n";
    for (const auto& line : lines) {
      std::string text = " ";
      for (size_t c = 0; c < line.size(); ++c) {
        const std::string pad(width[c] - line[c].size(), ' ');
        text.push_back(' ');
        text.append(right[c] ? pad : line[c]).append(right[c] ? line[c] : pad);
      }
      while (!text.empty() && text.back() == ' ') text.pop_back();
      out += text + "\n";
    }
  }
  return out;
}

std::string benchCsv(const BenchDoc& doc) {
  std::vector<std::string> keys;
  for (const Json& r : doc.rows())
    for (const auto& [k, v] : r.items())
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  std::string out;
  for (size_t c = 0; c < keys.size(); ++c) out += (c ? "," : "") + keys[c];
  out += "\n";
  for (const Json& r : doc.rows()) {
    for (size_t c = 0; c < keys.size(); ++c) {
      if (c) out += ",";
      if (!r.contains(keys[c])) continue;
      const Json& v = r.at(keys[c]);
      if (v.is_string()) out += quoted(v.get<std::string>());
      else if (v.is_boolean()) out += v.get<bool>() ? "1" : "0";
      else if (v.is_structured()) out += quoted(v.dump());
      else out += v.dump();
    }
    out += "\n";
  }
  return out;
}

}  // namespace shadelab::report
