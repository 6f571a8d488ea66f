#pragma once
// PNG files of rendered frames, through libpng's simplified API (png_image), RGB 8 bits.
//
//   PngSequence pngs(run_folder / "frames");   // frame_000000.png, frame_000001.png, ...
//   pngs.write(renderer.render(m, d, overlay));
//
// Writing a frame returns a status (the caller logs it, the run goes on); reading is for tests and
// tools and throws.

#include <filesystem>
#include <string>

#include "duet/sim/render.hpp"

namespace duet::sim {

struct PngStatus {
  bool ok = true;
  std::string message;  // empty when ok
};

// Writes `frame` as an RGB PNG; fast zlib compression (frames are many, disks are large).
PngStatus write_png(const std::filesystem::path& file, const Frame& frame);

// Reads an 8-bit PNG of any colour type as RGB. Throws duet::InputError naming the file.
Frame read_png(const std::filesystem::path& file);

// Numbered frames in one folder: <folder>/frame_000000.png, frame_000001.png, ...
class PngSequence {
 public:
  // Creates the folder if needed; throws duet::RuntimeFailure if it cannot.
  explicit PngSequence(std::filesystem::path folder, int first_index = 0);

  PngStatus write(const Frame& frame);

  // The file the next write() goes to.
  std::filesystem::path next_path() const;
  int frames_written() const { return written_; }
  const std::filesystem::path& folder() const { return folder_; }

 private:
  std::filesystem::path folder_;
  int next_index_;
  int written_ = 0;
};

// "frame_000123.png"
std::string frame_file_name(int index);

}  // namespace duet::sim
