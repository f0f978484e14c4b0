#include "tools/gzip_lines.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <climits>
#include <cstring>
#include <stdexcept>

#include <zlib.h>

namespace botlab {
namespace {

// A CARMEN line holds at most a few hundred thousand numbers; the whole (decompressed) input is bounded
// so that an endless stream ends.
TextLimits carmen_limits() {
  TextLimits l;
  l.max_line_bytes = std::size_t{16} << 20;
  l.max_total_bytes = int64_t{16} << 30;
  return l;
}

}  // namespace

GzipLineReader::GzipLineReader(const std::string& path) : path_(path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw std::runtime_error(path + ": is a directory, not a log file");
  // O_NONBLOCK for the open only: a FIFO without a writer would block open(2) for ever.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw std::runtime_error(path + ": cannot open (" + std::strerror(errno) + ")");
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  gzFile f = gzdopen(fd, "rb");
  if (f == nullptr) {
    ::close(fd);
    throw std::runtime_error(path + ": cannot open (" + std::strerror(errno) + ")");
  }
  gzbuffer(f, 1 << 16);
  gz_ = f;
  // zlib reads plain files transparently; a corrupt or truncated stream is reported by gzread, once
  // the lines decompressed before it have been returned.
  ByteSource src = [f, path](char* buf, std::size_t cap) -> std::size_t {
    const int n = gzread(f, buf, static_cast<unsigned>(std::min<std::size_t>(cap, INT_MAX)));
    if (n > 0) return static_cast<std::size_t>(n);
    // The end, or an error: a truncated stream ends with Z_BUF_ERROR ("unexpected end of file").
    int err = Z_OK;
    const char* msg = gzerror(f, &err);
    if (n == 0 && (err == Z_OK || err == Z_STREAM_END)) return 0;
    throw std::runtime_error(path + ": gzip read error: " + (err == Z_ERRNO ? std::strerror(errno) : msg));
  };
  lines_ = std::make_unique<LineReader>(path, std::move(src), carmen_limits());
}

GzipLineReader::~GzipLineReader() {
  if (gz_ != nullptr) gzclose(static_cast<gzFile>(gz_));
}

bool GzipLineReader::next(std::string* line) {
  try {
    return lines_->next(line);
  } catch (const TextInputError& e) {
    // Damaged deflate data decompresses to garbage before zlib notices: say where the bytes came from.
    if (gzdirect(static_cast<gzFile>(gz_)) == 0 && std::strstr(e.what(), "not a text file") != nullptr)
      throw TextInputError(std::string(e.what()) + " in the data decompressed from gzip (a corrupt gzip file?)");
    throw;
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    // Name the line the error was found after, as the LineReader's own errors do.
    if (what.find("gzip read error") != std::string::npos)
      throw std::runtime_error(path_ + ":" + std::to_string(lines_->line_number() + 1) + ": " +
                               what.substr(path_.size() + 2));
    throw;
  }
}

long GzipLineReader::line_number() const { return lines_->line_number(); }

}  // namespace botlab
