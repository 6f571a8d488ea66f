#include "html_page.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "duet/error.hpp"
#include "report_assets.hpp"

namespace duet::app::html {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string script_json(const std::string& json_text) {
  std::string out;
  out.reserve(json_text.size());
  for (std::size_t i = 0; i < json_text.size(); ++i) {
    out += json_text[i];
    if (json_text[i] == '<' && i + 1 < json_text.size() && json_text[i + 1] == '/') out += '\\';
  }
  return out;
}

std::string number(double x, int digits) {
  if (!std::isfinite(x)) return "null";
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", digits, x);
  return b;
}

std::string number_array(const std::vector<double>& v, int digits) {
  std::string out = "[";
  out.reserve(v.size() * 8 + 2);
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) out += ',';
    out += number(v[i], digits);
  }
  out += ']';
  return out;
}

std::string value_text(const json& v) {
  if (v.is_null()) return "—";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) return number(v.get<double>(), 4);
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + value_text(v[i]);
    return s + "]";
  }
  return v.dump();
}

std::string base64_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw RuntimeFailure("cannot read " + file.string());
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (n > 1) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (n > 2) v |= static_cast<unsigned char>(bytes[i + 2]);
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += n > 1 ? k[(v >> 6) & 63] : '=';
    out += n > 2 ? k[v & 63] : '=';
  }
  return out;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return {};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string relative_url(const fs::path& target, const fs::path& page) {
  const fs::path base = fs::weakly_canonical(fs::absolute(page)).parent_path();
  const fs::path rel = fs::weakly_canonical(fs::absolute(target)).lexically_relative(base);
  return rel.empty() ? target.generic_string() : rel.generic_string();
}

json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return json(json::value_t::discarded);
  return json::parse(in, nullptr, false);
}

namespace {
std::string joined(const std::string_view* chunks, std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s += chunks[i];
  return s;
}
#define DUET_ASSET(name) joined(assets::name, std::size(assets::name))
}  // namespace

std::string page(const std::string& title, const std::string& body, const std::string& data_json) {
  std::string s = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
                  "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
                  escape(title) + "</title>\n<style>\n";
  s += DUET_ASSET(kUplotCss);
  s += "\n";
  s += DUET_ASSET(kReportCss);
  s += "\n</style>\n</head>\n<body>\n";
  s += body;
  s += "\n<script id=\"duet-data\" type=\"application/json\">" + script_json(data_json) + "</script>\n<script>\n";
  s += DUET_ASSET(kUplotJs);
  s += "\n</script>\n<script>\n";
  s += DUET_ASSET(kReportJs);
  s += "\n</script>\n</body>\n</html>\n";
  return s;
}

std::string png_figures(const fs::path& dir) {
  std::vector<fs::path> pngs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".png") pngs.push_back(e.path());
  std::sort(pngs.begin(), pngs.end());
  std::string s;
  for (const fs::path& p : pngs)
    s += "<figure class=\"map\"><img alt=\"" + escape(p.filename().string()) + "\" src=\"data:image/png;base64," +
         base64_file(p) + "\"><figcaption>" + escape(p.filename().string()) + "</figcaption></figure>\n";
  return s;
}

}  // namespace duet::app::html
