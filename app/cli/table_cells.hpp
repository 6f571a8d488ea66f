#pragma once
// The cells of the CSV and Markdown tables `duet compare` and `duet sweep collect` write from the
// runs' summaries: one text per JSON value, numbers to 6 significant digits.

#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

namespace duet::app {

inline std::string table_number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

// null → "", a string as is, a boolean "true" / "false", a number, a list of numbers (a 6-vector)
// ';'-separated, anything else its JSON
inline std::string table_cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) return table_number(v.get<double>());
  if (v.is_array()) {
    std::string s;
    for (const nlohmann::json& e : v) {
      if (!s.empty()) s += ';';
      s += table_cell(e);
    }
    return s;
  }
  return v.dump();
}

// a CSV field: quoted (RFC 4180) when it holds a comma, a quote or a newline
inline std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

}  // namespace duet::app
