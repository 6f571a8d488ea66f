// libFuzzer target: the wrist-trajectory CSV reader behind `replay` (core/src/pose_generator.cpp).
// The only exception allowed out of read_wrist_csv is InputError; a file that reads has at least
// two rows, strictly increasing finite times and unit quaternions, and the replay generator built
// on it samples finite poses. docs/reliability.md.

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "duet/error.hpp"
#include "duet/pose_generator.hpp"

namespace {

namespace fs = std::filesystem;

[[noreturn]] void broken(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_wrist_csv: %s: %s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fs::path file = [] {
    const fs::path d = fs::temp_directory_path() / ("duet_fuzz_csv_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d / "fuzz.csv";
  }();
  std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  std::vector<duet::WristSample> samples;
  try {
    samples = duet::read_wrist_csv(file.string());
  } catch (const duet::InputError&) {
    return 0;
  } catch (const std::exception& e) {
    broken("an exception other than InputError", e.what());
  }
  if (samples.size() < 2) broken("fewer than two rows accepted", std::to_string(samples.size()));
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const duet::WristSample& w = samples[i];
    if (!std::isfinite(w.t) || !w.p.allFinite() || std::abs(w.q.norm() - 1.0) > 1e-9) broken("a bad row accepted", std::to_string(i));
    if (i > 0 && !(w.t > samples[i - 1].t)) broken("time not increasing", std::to_string(i));
  }
  // unfiltered (the raw finite differences) and filtered, at the samples and between them
  const double span = samples.back().t - samples.front().t;
  for (const double filter : {0.0, 0.05}) {
    duet::ReplayGenerator gen(samples, filter, duet::Isometry3d::Identity());
    for (std::size_t i = 0; i < samples.size() && i < 64; ++i) {
      const double t = samples[i].t - samples.front().t;
      for (const double at : {t, i + 1 < samples.size() ? 0.5 * (t + samples[i + 1].t - samples.front().t) : span}) {
        const duet::PoseSample s = gen.sample(at);
        if (!s.X.matrix().allFinite() || !s.V.allFinite()) broken("a sample that is not finite", std::to_string(at));
      }
    }
  }
  return 0;
}
