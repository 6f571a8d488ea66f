#pragma once
// Writing report.html (app/report/html_report.hpp) for `duet report` and `duet run --report`.

#include <cstdint>
#include <filesystem>

namespace duet::app {

// Writes the report of `dir` (a run, a comparison, a sweep, or a folder holding any of them) to
// `out` (empty: DIR/report.html, or DIR/index.html for a folder of results). A comparison's or a
// sweep's runs get their own report.html first, and so does every report an index links. Returns
// the page written. Throws InputError for a folder that cannot be read, RuntimeFailure when a page
// cannot be written.
// A run's video is embedded in its page when it is at most `embed_video_max` bytes, else referenced.
std::filesystem::path write_report(const std::filesystem::path& dir, const std::filesystem::path& out = {},
                                   std::uintmax_t embed_video_max = 1 << 20);

}  // namespace duet::app
