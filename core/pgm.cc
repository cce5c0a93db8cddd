#include "core/pgm.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>

#include "core/error.h"

namespace doornav {
namespace {

class Cursor {
 public:
  Cursor(const std::string& bytes, const std::string& name) : s_(bytes), name_(name) {}

  // Skips whitespace and '#' comments (allowed anywhere in the header).
  void SkipSpace() {
    while (pos_ < s_.size()) {
      if (s_[pos_] == '#') {
        while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(s_[pos_]))) {
        ++pos_;
      } else {
        break;
      }
    }
  }
  long Integer(const char* what) {
    SkipSpace();
    const size_t start = pos_;
    while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    if (pos_ == start) {
      throw InputError(name_ + ": bad PGM: expected " + std::string(what) +
                       (pos_ >= s_.size() ? " (file ends early)" : ""));
    }
    if (pos_ - start > 9) throw InputError(name_ + ": bad PGM: " + what + " too large");
    return std::strtol(s_.c_str() + start, nullptr, 10);
  }
  size_t pos() const { return pos_; }
  void Advance(size_t n) { pos_ += n; }
  bool AtEnd() const { return pos_ >= s_.size(); }

 private:
  const std::string& s_;
  const std::string& name_;
  size_t pos_ = 0;
};

}  // namespace

GreyImage ParsePgm(const std::string& bytes, const std::string& name) {
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '5' && bytes[1] != '2')) {
    throw InputError(name + ": not a PGM file (expected P5 or P2 magic)");
  }
  const bool binary = bytes[1] == '5';
  Cursor c(bytes, name);
  c.Advance(2);
  GreyImage img;
  img.width = static_cast<int>(c.Integer("width"));
  img.height = static_cast<int>(c.Integer("height"));
  const long maxval = c.Integer("maxval");
  if (img.width <= 0 || img.height <= 0) throw InputError(name + ": bad PGM: empty image");
  if (static_cast<long long>(img.width) * img.height > 400000000LL) {
    throw InputError(name + ": bad PGM: image too large");
  }
  if (maxval < 1 || maxval > 65535) throw InputError(name + ": bad PGM: maxval must be 1..65535");
  const size_t n = static_cast<size_t>(img.width) * img.height;
  auto scale = [maxval](long v) {
    return static_cast<uint8_t>(maxval == 255 ? v : (v * 255 + maxval / 2) / maxval);
  };
  if (binary) {
    c.Advance(1);  // exactly one whitespace byte after maxval
    const size_t bpp = maxval > 255 ? 2 : 1;
    const size_t available = c.pos() <= bytes.size() ? (bytes.size() - c.pos()) / bpp : 0;
    if (available < n) {
      throw InputError(name + ": bad PGM: truncated: " + std::to_string(available) + " of " +
                       std::to_string(n) + " pixels");
    }
    img.pixels.resize(n);
    const auto* p = reinterpret_cast<const uint8_t*>(bytes.data() + c.pos());
    for (size_t i = 0; i < n; ++i) {
      const long v = bpp == 1 ? p[i] : (static_cast<long>(p[2 * i]) << 8) | p[2 * i + 1];
      if (v > maxval) throw InputError(name + ": bad PGM: pixel value above maxval");
      img.pixels[i] = scale(v);
    }
  } else {
    // Every pixel takes a byte at least: a header promising more than the
    // file holds is refused before anything is allocated.
    const size_t left = bytes.size() - std::min(bytes.size(), c.pos());
    if (left < n) {
      throw InputError(name + ": bad PGM: truncated: " + std::to_string(n) + " pixels promised, " +
                       std::to_string(left) + " bytes left");
    }
    img.pixels.resize(n);
    for (size_t i = 0; i < n; ++i) {
      c.SkipSpace();
      if (c.AtEnd()) {
        throw InputError(name + ": bad PGM: truncated: " + std::to_string(i) + " of " +
                         std::to_string(n) + " pixels");
      }
      const long v = c.Integer("pixel value");
      if (v > maxval) throw InputError(name + ": bad PGM: pixel value above maxval");
      img.pixels[i] = scale(v);
    }
  }
  return img;
}

std::string EncodePgm(const GreyImage& image, bool ascii) {
  std::string out = std::string(ascii ? "P2" : "P5") + "\n" + std::to_string(image.width) + " " +
                    std::to_string(image.height) + "\n255\n";
  if (!ascii) {
    out.append(image.pixels.begin(), image.pixels.end());
    return out;
  }
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      out += std::to_string(image.pixels[static_cast<size_t>(y) * image.width + x]);
      out += x + 1 < image.width ? ' ' : '\n';
    }
  }
  return out;
}

}  // namespace doornav
