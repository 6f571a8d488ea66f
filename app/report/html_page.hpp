#pragma once
// The pieces every report page is made of (html_report.hpp): escaping, numbers, the page shell
// with the inlined scripts and styles.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace duet::app::html {

// text for an HTML element or attribute (& < > " ' escaped)
std::string escape(std::string_view s);
// a JSON text safe inside <script type="application/json"> ("</" written "<\/")
std::string script_json(const std::string& json_text);
// a number with `digits` significant digits; NaN and infinities as JSON null
std::string number(double x, int digits = 5);
// a JSON array of numbers, `digits` significant digits each
std::string number_array(const std::vector<double>& v, int digits = 5);
// a summary value as a table cell: numbers with 4 significant digits, lists in brackets
std::string value_text(const nlohmann::json& v);
// base64 (RFC 4648) of a file's bytes; throws RuntimeFailure when it cannot be read
std::string base64_file(const std::filesystem::path& file);
// the file's text ("" when it cannot be read)
std::string read_text(const std::filesystem::path& file);
// `target` relative to the folder of `page`, with '/' separators (a URL path)
std::string relative_url(const std::filesystem::path& target, const std::filesystem::path& page);
// the JSON of a file, or a discarded value when it cannot be read or parsed
nlohmann::json read_json(const std::filesystem::path& file);

// A whole page: <head> with the title and the inlined styles, `body`, the data as
// <script id="duet-data" type="application/json">, then uPlot and report.js inlined.
std::string page(const std::string& title, const std::string& body, const std::string& data_json);

// the PNG files of a folder (sorted by name) as <figure>s with embedded images
std::string png_figures(const std::filesystem::path& dir);

}  // namespace duet::app::html
