#include "bikesim/platform/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace bikesim::platform {
namespace {

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

InputFileResult failure(const std::string& path, std::string_view what, const std::string& why,
                        std::size_t max) {
  InputFileResult r;
  r.error = path + ": " + std::string(what) + " " + why + "; allowed: a regular file of at most " +
            std::to_string(max) + " bytes";
  return r;
}

}  // namespace

InputFileResult read_input_file(const std::string& path, std::size_t max_bytes, std::string_view what) {
  if (path.find('\0') != std::string::npos)
    return failure("(path)", what, "path contains a NUL byte", max_bytes);
  // O_NONBLOCK: opening a FIFO for reading must not wait for a writer; the type check below then refuses it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    const int e = errno;
    return failure(
        path, what,
        e == ENOENT ? "does not exist" : std::string("cannot be opened (") + std::strerror(e) + ")",
        max_bytes);
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    return failure(path, what, std::string("cannot be examined (") + std::strerror(e) + ")", max_bytes);
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return failure(path, what, std::string("is ") + kind_of(st.st_mode), max_bytes);
  }
  if (static_cast<std::size_t>(st.st_size) > max_bytes) {
    ::close(fd);
    return failure(path, what, "is too large (" + std::to_string(st.st_size) + " bytes)", max_bytes);
  }
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  // Read one byte more than the size, to notice a file that grows while it is read (bounded by max_bytes).
  char probe = 0;
  for (;;) {
    char* dst = got < text.size() ? text.data() + got : &probe;
    const std::size_t want = got < text.size() ? text.size() - got : 1;
    const ssize_t n = ::read(fd, dst, want);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      return failure(path, what, std::string("cannot be read (") + std::strerror(e) + ")", max_bytes);
    }
    if (n == 0) break;
    if (got >= text.size()) {
      ::close(fd);
      return failure(path, what, "grew while it was read", max_bytes);
    }
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
  text.resize(got);
  InputFileResult r;
  r.text = std::move(text);
  return r;
}

std::string_view utf8_prefix(std::string_view text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return text;
  std::size_t cut = max_bytes;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // a continuation byte
  return text.substr(0, cut);
}

std::string excerpt_for_message(std::string_view value, std::size_t max_chars) {
  std::string out;
  for (const char ch : utf8_prefix(value, max_chars)) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) {
      char buf[8];
      (void)std::snprintf(buf, sizeof buf, "\\x%02x", c);  // 4 characters always fit
      out += buf;
    } else {
      out.push_back(static_cast<char>(c));
    }
  }
  if (value.size() > max_chars) out += "... (" + std::to_string(value.size()) + " bytes)";
  return out;
}

}  // namespace bikesim::platform
