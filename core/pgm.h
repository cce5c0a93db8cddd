#ifndef DOORNAV_CORE_PGM_H_
#define DOORNAV_CORE_PGM_H_

#include <cstdint>
#include <string>
#include <vector>

namespace doornav {

// An 8-bit grey image, row 0 at the top.
struct GreyImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  // row-major, width * height
};

// Parses a PGM (P5 binary or P2 ASCII, maxval 1..65535; other maxvals are
// scaled to 0..255). Errors say what is wrong: "truncated: 2 of 2500 pixels".
// Throws InputError prefixed with `name`.
GreyImage ParsePgm(const std::string& bytes, const std::string& name);

// Encodes as P5 (or P2 when ascii), maxval 255.
std::string EncodePgm(const GreyImage& image, bool ascii);

}  // namespace doornav

#endif  // DOORNAV_CORE_PGM_H_
