#include "rhizodem/io/file_format.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "rhizodem/core/errors.h"

namespace rhizodem {

std::string Fnv1a::hex() const {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, h_);
  return buf;
}

std::string hexDouble(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

void replaceFileDurably(const std::string& path, const std::string& bytes, const std::string& what) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw ConfigError("cannot write " + what + " '" + tmp + "': " + std::strerror(errno));
  const auto fail = [&](const std::string& doing, int err, bool open) {
    if (open) ::close(fd);
    ::unlink(tmp.c_str());
    throw ConfigError(doing + ": " + std::strerror(err) + " (an existing '" + path +
                      "' is left as it was)");
  };
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t k = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) fail("error writing " + what + " '" + tmp + "'", k < 0 ? errno : ENOSPC, true);
    done += static_cast<std::size_t>(k);
  }
  if (::fsync(fd) != 0) fail("error writing " + what + " '" + tmp + "'", errno, true);
  if (::close(fd) != 0) fail("error writing " + what + " '" + tmp + "'", errno, false);
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    fail("cannot rename '" + tmp + "' to '" + path + "'", errno, false);
  // The rename itself reaches the disk with the directory.
  const std::string dir = path.find('/') == std::string::npos ? "." : path.substr(0, path.rfind('/') + 1);
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

std::string readWholeFile(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("cannot read " + what + " '" + path + "'");
  std::ostringstream os;
  os << in.rdbuf();
  if (in.bad()) throw ConfigError("error reading " + what + " '" + path + "'");
  return os.str();
}

}  // namespace rhizodem
