#pragma once
// report.html: one self-contained page per run, comparison, sweep or folder of results
// (docs/reports.md). Scripts (uPlot, duet's report.js), styles and data are inlined; nothing is
// fetched when the page is viewed except a video too large to embed, referenced beside it.
//
//   run         RUN_DIR (summary.json, scenario.yaml, log.csv, maybe video.mp4): the verdict of every
//               expect: line, the key figures, the time series decimated min/max per pixel column
//               (log_table.hpp), the video with a time cursor shared with the charts
//   comparison  COMPARE_DIR (comparison.json of `duet compare`): the table, maps of the worst
//               max |error| / tolerance per scenario and method, each row linking to its run's report
//   sweep       SWEEP_DIR (sweep.json): its table, each row linking to its run's report, its maps
//   index       a folder holding any of those: a page linking each one's report

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace duet::app {

enum class ReportKind { run, comparison, sweep, index };

// What a folder is, from the files in it; throws InputError when it is none of the kinds.
ReportKind report_kind(const std::filesystem::path& dir);

struct RunReportOptions {
  std::filesystem::path out;                // the page's file (links and the video are relative to it)
  std::map<std::string, double> tau_max;    // per QP joint (URDF effort), N·m; empty: torques in N·m
  std::map<std::string, double> qd_max;     // per QP joint (URDF velocity), rad/s: with the log's qd_<joint>
  double tn_knee = 0.5;                     // columns, torques against the T-N curve at the joint's speed
  std::vector<bool> bimanual_by_phase;      // the bimanual task on in phase i (the band exists only
                                            // then: the band charts leave the others blank); empty: on
  std::size_t buckets = 1500;               // pixel columns the decimation keeps min and max for
  std::uintmax_t embed_video_max = 1 << 20; // a video up to this size (bytes) is embedded in the page
};

// The page of the run in `dir`. Throws InputError (file, key) when summary.json or log.csv cannot
// be read.
std::string run_report_html(const std::filesystem::path& dir, const RunReportOptions& options);

// The page of a comparison or a sweep in `dir`, written to `out`: each row links to
// <run folder>/report.html (relative to `out`).
std::string comparison_report_html(const std::filesystem::path& dir, const std::filesystem::path& out);
std::string sweep_report_html(const std::filesystem::path& dir, const std::filesystem::path& out);

// the run folders of a comparison (comparison.json's rows) or of a sweep (sweep.json's rows, or
// runs.jsonl's output folders), in table order
std::vector<std::filesystem::path> collection_runs(const std::filesystem::path& dir, ReportKind kind);

// A page linking the reports of `entries` (each a folder of a kind other than index, with its
// report page); `out` is the page's file.
struct IndexEntry {
  std::filesystem::path dir;
  std::filesystem::path report;
  ReportKind kind;
};
std::string index_html(const std::filesystem::path& dir, const std::vector<IndexEntry>& entries,
                       const std::filesystem::path& out);

}  // namespace duet::app
