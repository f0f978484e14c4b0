#include "common/text_input.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <new>

namespace botlab {
namespace {

constexpr std::size_t kChunkBytes = 1 << 16;

// Control characters that appear in text files: tab, newline, vertical tab, form feed, carriage return.
bool text_byte(unsigned char c) { return c >= 0x20 ? c != 0x7f : (c >= '\t' && c <= '\r'); }

std::string byte_hex(unsigned char c) {
  char s[8];
  std::snprintf(s, sizeof s, "0x%02x", c);
  return s;
}

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

ByteSource open_text_source(const std::string& path, int64_t* size_hint) {
  auto fd = std::make_shared<Fd>();
  // O_NONBLOCK for the open only: a FIFO without a writer would block open(2) for ever; reads then
  // block as usual (and end at once when no one writes).
  fd->fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd->fd < 0) throw TextInputError(path + ": cannot open (" + std::strerror(errno) + ")");
  const int flags = ::fcntl(fd->fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd->fd, F_SETFL, flags & ~O_NONBLOCK);
  struct stat st {};
  if (::fstat(fd->fd, &st) != 0) throw TextInputError(path + ": cannot read (" + std::strerror(errno) + ")");
  if (S_ISDIR(st.st_mode)) throw TextInputError(path + ": is a directory, not a text file");
  if (size_hint) *size_hint = S_ISREG(st.st_mode) ? static_cast<int64_t>(st.st_size) : -1;
  return [fd, path](char* buf, std::size_t cap) -> std::size_t {
    for (;;) {
      const ssize_t n = ::read(fd->fd, buf, cap);
      if (n >= 0) return static_cast<std::size_t>(n);
      if (errno == EINTR) continue;
      throw TextInputError(path + ": read error (" + std::strerror(errno) + ")");
    }
  };
}

LineReader::LineReader(std::string name, ByteSource source, TextLimits limits)
    : name_(std::move(name)), source_(std::move(source)), limits_(limits) {}

LineReader::LineReader(const std::string& path, TextLimits limits)
    : LineReader(path, open_text_source(path), limits) {}

void LineReader::fail(const std::string& what) const { throw TextInputError(name_ + ":" + what); }

void LineReader::check_chunk(const char* p, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(p[i]);
    if (c == '\n') {
      ++scan_line_;
    } else if (!text_byte(c)) {
      fail(std::to_string(scan_line_) + ": not a text file (byte " + byte_hex(c) + " at offset " +
           std::to_string(consumed_ + static_cast<int64_t>(i)) + ")");
    }
  }
}

bool LineReader::fill() {
  if (eof_) return false;
  if (pos_ > 0) {  // drop what was returned so the buffer holds at most one line and a chunk
    buf_.erase(0, pos_);
    pos_ = 0;
  }
  const std::size_t old = buf_.size();
  // One byte past the limit at most, to tell "exactly at the limit" from "longer".
  const int64_t allowed = std::max<int64_t>(1, limits_.max_total_bytes - consumed_ + 1);
  const std::size_t want = static_cast<std::size_t>(std::min<int64_t>(kChunkBytes, allowed));
  try {
    buf_.resize(old + want);
  } catch (const std::bad_alloc&) {
    fail(std::to_string(scan_line_) + ": out of memory");
  }
  const std::size_t n = source_(&buf_[old], want);
  buf_.resize(old + n);
  if (n == 0) {
    eof_ = true;
    return false;
  }
  check_chunk(buf_.data() + old, n);
  consumed_ += static_cast<int64_t>(n);
  if (consumed_ > limits_.max_total_bytes)
    fail(std::to_string(scan_line_) + ": input longer than the limit of " +
         std::to_string(limits_.max_total_bytes) + " bytes (not the file expected, or a stream without end)");
  return true;
}

bool LineReader::next(std::string* line) {
  std::size_t scanned = pos_;  // no '\n' in [pos_, scanned)
  for (;;) {
    const std::size_t nl = buf_.find('\n', scanned);
    const std::size_t end = nl == std::string::npos ? buf_.size() : nl;
    if (end - pos_ > limits_.max_line_bytes)
      fail(std::to_string(line_ + 1) + ": line longer than the limit of " + std::to_string(limits_.max_line_bytes) +
           " bytes (not a text file of the expected kind?)");
    if (nl != std::string::npos) {
      line->assign(buf_, pos_, nl - pos_);
      pos_ = nl + 1;
      break;
    }
    const std::size_t searched = buf_.size() - pos_;
    if (!fill()) {
      if (pos_ == buf_.size()) return false;
      line->assign(buf_, pos_, std::string::npos);  // the last line has no newline
      pos_ = buf_.size();
      break;
    }
    scanned = pos_ + searched;  // fill() moved the unreturned bytes to the front
  }
  ++line_;
  if (!line->empty() && line->back() == '\r') line->pop_back();
  return true;
}

void LineReader::read_rest(std::string* out) {
  try {
    out->append(buf_, pos_, std::string::npos);
    pos_ = buf_.size();
    while (fill()) {
      out->append(buf_, pos_, std::string::npos);
      pos_ = buf_.size();
    }
  } catch (const std::bad_alloc&) {
    fail(std::to_string(scan_line_) + ": out of memory after " + std::to_string(consumed_) + " bytes");
  }
}

std::string read_text_file(const std::string& path, const TextLimits& limits) {
  int64_t size = -1;
  LineReader r(path, open_text_source(path, &size), limits);
  std::string text;
  try {
    if (size > 0 && size <= limits.max_total_bytes) text.reserve(static_cast<std::size_t>(size));
  } catch (const std::bad_alloc&) {
    throw TextInputError(path + ": out of memory for " + std::to_string(size) + " bytes");
  }
  r.read_rest(&text);
  return text;
}

std::string quote_excerpt(const std::string& piece, std::size_t max_chars) {
  std::string out;
  for (const char ch : piece) {
    const auto c = static_cast<unsigned char>(ch);
    char shown[8] = {ch, '\0'};
    if (c < 0x20 || c >= 0x7f || c == '\\') std::snprintf(shown, sizeof shown, "\\x%02x", c);
    if (out.size() + std::strlen(shown) > max_chars) return "'" + out + "'...";
    out += shown;
  }
  return "'" + out + "'";
}

}  // namespace botlab
