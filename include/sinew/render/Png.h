#pragma once
// PNG files of RGBA8 Images through libpng.
#include <cstdint>
#include <string>
#include <vector>

#include "sinew/render/Image.h"

namespace sinew::render {

// The PNG bytes of an image (8-bit RGBA, no interlace); empty on an empty image or error.
std::vector<std::uint8_t> encodePng(const Image& image);

// Writes atomically: a temporary file next to `path`, then rename. False plus a message
// on failure (the old file, if any, is left untouched).
[[nodiscard]] bool writePng(const Image& image, const std::string& path,
                            std::string* error = nullptr);

// Reads any PNG (grey, palette, RGB, 16-bit...) as RGBA8.
[[nodiscard]] bool readPng(const std::string& path, Image& image, std::string* error = nullptr);
[[nodiscard]] bool decodePng(const std::vector<std::uint8_t>& bytes, Image& image,
                             std::string* error = nullptr);

}  // namespace sinew::render
