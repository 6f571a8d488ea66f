// duet report RUN_DIR|COMPARE_DIR|SWEEP_DIR|RESULTS_DIR [--out FILE]

#include <cstdio>
#include <fstream>

#include "commands.hpp"
#include "duet/error.hpp"
#include "duet/robot_model.hpp"
#include "expect.hpp"
#include "home_pose.hpp"
#include "html_report.hpp"
#include "paths.hpp"
#include "report_writer.hpp"

namespace duet::app {
namespace {

namespace fs = std::filesystem;

void write_file(const fs::path& out, const std::string& text) {
  if (out.has_parent_path()) fs::create_directories(out.parent_path());
  std::ofstream f(out, std::ios::binary);
  f << text;
  if (!f) throw RuntimeFailure("cannot write " + out.string());
}

// what the run's scenario and robot model say that its log does not: τ_max and q̇_max of the QP
// joints (the URDF the resolved scenario.yaml names), the T-N knee (ik.torque_speed.knee) and the
// phases with the bimanual task. Left empty when the scenario cannot be read (the report then draws
// torques in N·m and the band in every phase).
void model_facts(const fs::path& run_dir, RunReportOptions& o) {
  try {
    const Scenario s = load_scenario((run_dir / "scenario.yaml").string());
    bool bimanual = s.ik.bimanual;
    for (const PhaseSpec& ph : s.phases) o.bimanual_by_phase.push_back(bimanual = ph.bimanual.value_or(bimanual));
    const RobotModel model = RobotModel::from_urdf(data_path(s.urdf).string(), qp_joint_names());
    for (int i = 0; i < model.nv(); ++i) {
      const std::string& j = model.joint_names()[static_cast<std::size_t>(i)];
      o.tau_max[j] = model.tau_max()[i];
      o.qd_max[j] = model.qd_max()[i];
    }
    o.tn_knee = s.ik.tn_knee;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "duet report: %s: torques in N·m, the band in every phase (%s)\n", run_dir.c_str(), e.what());
  }
}

fs::path write_run_report(const fs::path& dir, const fs::path& out, std::uintmax_t embed_video_max) {
  RunReportOptions o;
  o.out = out;
  o.embed_video_max = embed_video_max;
  model_facts(dir, o);
  write_file(out, run_report_html(dir, o));
  return out;
}

// the folders under `dir` (not below one of a kind other than index) that have a report
void find_entries(const fs::path& dir, int depth, std::vector<IndexEntry>& entries) {
  std::vector<fs::path> subdirs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory()) subdirs.push_back(e.path());
  std::sort(subdirs.begin(), subdirs.end());
  for (const fs::path& sub : subdirs) {
    const ReportKind k = report_kind(sub);
    if (k != ReportKind::index) entries.push_back({sub, sub / "report.html", k});
    else if (depth > 0) find_entries(sub, depth - 1, entries);
  }
}

}  // namespace

fs::path write_report(const fs::path& dir, const fs::path& out_arg, std::uintmax_t embed_video_max) {
  const ReportKind kind = report_kind(dir);
  const fs::path out = !out_arg.empty() ? out_arg : dir / (kind == ReportKind::index ? "index.html" : "report.html");
  switch (kind) {
    case ReportKind::run: return write_run_report(dir, out, embed_video_max);
    case ReportKind::comparison:
    case ReportKind::sweep: {
      for (const fs::path& run : collection_runs(dir, kind))
        if (!run.empty() && fs::exists(run / "summary.json")) write_run_report(run, run / "report.html", embed_video_max);
      write_file(out, kind == ReportKind::comparison ? comparison_report_html(dir, out) : sweep_report_html(dir, out));
      return out;
    }
    case ReportKind::index: {
      std::vector<IndexEntry> entries;
      find_entries(dir, 2, entries);
      if (entries.empty()) throw InputError(dir.string(), "", "no run, comparison or sweep in this folder");
      for (const IndexEntry& e : entries) write_report(e.dir, e.report, embed_video_max);
      write_file(out, index_html(dir, entries, out));
      return out;
    }
  }
  return out;
}

void add_report_commands(Commands& c) {
  struct Args {
    std::string dir, out;
    std::uintmax_t embed_video_max = 1 << 20;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = c.root.add_subcommand(
      "report", "Write report.html: a run's verdicts, figures, charts and video, or a comparison's or sweep's table "
                "and maps, in one self-contained page");
  cmd->add_option("dir", args->dir, "A run folder, a duet compare folder, a sweep folder, or a folder holding them")
      ->required();
  cmd->add_option("--out", args->out, "The page (default DIR/report.html; DIR/index.html for a folder of results)");
  cmd->add_option("--embed-video-max", args->embed_video_max,
                  "A run's video.mp4 up to this many bytes is embedded in the page; a larger one is referenced "
                  "beside it")
      ->capture_default_str();
  cmd->callback([args, &c] {
    const fs::path page = write_report(args->dir, args->out, args->embed_video_max);
    std::fprintf(stderr, "duet report: %s\n", page.c_str());
    c.exit_code = kExitOk;
  });
}

}  // namespace duet::app
