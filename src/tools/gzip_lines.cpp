#include "tools/gzip_lines.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <zlib.h>

namespace botlab {

GzipLineReader::GzipLineReader(const std::string& path) : path_(path) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (f == nullptr) throw std::runtime_error(path + ": cannot open (" + std::strerror(errno) + ")");
  gzbuffer(f, 1 << 16);
  gz_ = f;
}

GzipLineReader::~GzipLineReader() {
  if (gz_ != nullptr) gzclose(static_cast<gzFile>(gz_));
}

bool GzipLineReader::next(std::string* line) {
  gzFile f = static_cast<gzFile>(gz_);
  line->clear();
  char buf[8192];
  bool got = false;
  for (;;) {
    if (gzgets(f, buf, sizeof buf) == nullptr) {
      // The end, or an error: zlib reports a truncated or corrupt stream only here, once the lines
      // decompressed before it have been read.
      int err = Z_OK;
      const char* msg = gzerror(f, &err);
      if (err != Z_OK && err != Z_STREAM_END) {
        throw std::runtime_error(path_ + ":" + std::to_string(line_number_ + 1) + ": gzip read error: " +
                                 (err == Z_ERRNO ? std::strerror(errno) : msg));
      }
      break;
    }
    got = true;
    const size_t n = std::strlen(buf);
    if (n > 0 && buf[n - 1] == '\n') {
      line->append(buf, n - 1);
      break;
    }
    line->append(buf, n);
  }
  if (!got) return false;
  if (!line->empty() && line->back() == '\r') line->pop_back();
  ++line_number_;
  return true;
}

}  // namespace botlab
