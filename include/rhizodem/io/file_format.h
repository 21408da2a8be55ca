// What rhizodem's own file formats (sample files, checkpoints) share: their
// FNV-1a 64 checksum, doubles written as exact hex text, and the durable
// replacement of a file, so that an existing file is only ever replaced by a
// complete one and a failed write leaves it as it was.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace rhizodem {

// FNV-1a 64 over bytes, in as many pieces as wanted.
class Fnv1a {
 public:
  static constexpr std::uint64_t kOffset = 0xcbf29ce484222325ull;
  explicit Fnv1a(std::uint64_t h = kOffset) : h_(h) {}
  Fnv1a& add(const void* data, std::size_t n) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) h_ = (h_ ^ p[k]) * 0x100000001b3ull;
    return *this;
  }
  // A text line and its newline, as the line is written to the file.
  Fnv1a& line(const std::string& s) {
    add(s.data(), s.size());
    const char nl = '\n';
    return add(&nl, 1);
  }
  std::uint64_t value() const { return h_; }
  std::string hex() const;  // 16 lower-case hex digits

 private:
  std::uint64_t h_;
};

// The exact value as C99 hex text ("%a"): strtod reads back the same bits.
std::string hexDouble(double v);

// Writes `bytes` to PATH.tmp, flushes it to disk (fsync), renames it over
// `path` and flushes the directory. On any failure the temporary file is
// removed, an existing file at `path` is left as it was, and ConfigError
// names `what`, the path and the system's reason.
void replaceFileDurably(const std::string& path, const std::string& bytes, const std::string& what);

// The whole file; ConfigError naming `what` and the path if it cannot be read.
std::string readWholeFile(const std::string& path, const std::string& what);

}  // namespace rhizodem
