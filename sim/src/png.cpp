#include "duet/sim/png.hpp"

#include <png.h>

#include <cstdio>
#include <cstring>
#include <system_error>

#include "duet/error.hpp"

namespace duet::sim {

PngStatus write_png(const std::filesystem::path& file, const Frame& frame) {
  if (frame.width <= 0 || frame.height <= 0 || frame.rgb.size() != std::size_t(frame.width) * frame.height * 3) {
    return {false, "png: " + file.string() + ": frame has no pixels or a wrong buffer size"};
  }
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = png_uint_32(frame.width);
  image.height = png_uint_32(frame.height);
  image.format = PNG_FORMAT_RGB;
  image.flags = PNG_IMAGE_FLAG_FAST;
  // rows top-down, stride 3 * width, no colour map
  const int ok = png_image_write_to_file(&image, file.c_str(), 0, frame.rgb.data(), png_int_32(3 * frame.width), nullptr);
  if (!ok) {
    PngStatus status{false, "png: cannot write " + file.string() + ": " + image.message};
    png_image_free(&image);
    return status;
  }
  return {};
}

Frame read_png(const std::filesystem::path& file) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, file.c_str())) {
    throw InputError(file.string(), "", std::string("cannot read PNG: ") + image.message);
  }
  image.format = PNG_FORMAT_RGB;  // libpng converts grey, palette and alpha images to RGB
  Frame frame;
  frame.width = int(image.width);
  frame.height = int(image.height);
  frame.rgb.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, frame.rgb.data(), png_int_32(3 * frame.width), nullptr)) {
    const std::string message = image.message;
    png_image_free(&image);
    throw InputError(file.string(), "", "cannot decode PNG: " + message);
  }
  return frame;
}

std::string frame_file_name(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06d.png", index);
  return name;
}

PngSequence::PngSequence(std::filesystem::path folder, int first_index)
    : folder_(std::move(folder)), next_index_(first_index) {
  std::error_code ec;
  std::filesystem::create_directories(folder_, ec);
  if (ec || !std::filesystem::is_directory(folder_)) {
    throw RuntimeFailure("png: cannot create the frame folder " + folder_.string() + ": " + ec.message());
  }
}

std::filesystem::path PngSequence::next_path() const { return folder_ / frame_file_name(next_index_); }

PngStatus PngSequence::write(const Frame& frame) {
  PngStatus status = write_png(next_path(), frame);
  if (status.ok) {
    ++next_index_;
    ++written_;
  }
  return status;
}

}  // namespace duet::sim
