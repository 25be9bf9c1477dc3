// Key files: open once, check the open file's mode, read (docs/security.md "Keys").
#include "common/secret_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace g2u {

std::optional<std::string> read_secret_file(const std::string& path, const std::string& what,
                                            std::size_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    if (errno == ENOENT) return std::nullopt;
    throw std::runtime_error(what + ": " + std::strerror(errno));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw std::runtime_error(what + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw std::runtime_error(what + ": not a regular file");
  if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    throw std::runtime_error(what + ": group or others may access it (mode " + mode + "): chmod 600 " + path);
  }
  // One byte past the limit tells "too long" from "exactly max_bytes".
  std::string text(max_bytes + 1, '\0');
  std::size_t n = 0;
  while (n < text.size()) {
    const ssize_t r = ::read(fd, text.data() + n, text.size() - n);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw std::runtime_error(what + ": " + std::strerror(errno));
    if (r == 0) break;
    n += static_cast<std::size_t>(r);
  }
  if (n > max_bytes) throw std::runtime_error(what + ": longer than " + std::to_string(max_bytes) + " bytes");
  text.resize(n);
  return text;
}

}  // namespace g2u
