#pragma once
// Reads a text file line by line, gzip-compressed or not (zlib reads plain files transparently),
// bounded and checked as text by common/text_input.hpp's LineReader.
#include <memory>
#include <string>

#include "common/text_input.hpp"

namespace botlab {

class GzipLineReader {
 public:
  // Throws std::runtime_error naming the file when it cannot be opened.
  explicit GzipLineReader(const std::string& path);
  ~GzipLineReader();
  GzipLineReader(const GzipLineReader&) = delete;
  GzipLineReader& operator=(const GzipLineReader&) = delete;

  // Reads the next line (without its newline) into *line. Returns false at the end of the file.
  // Throws std::runtime_error naming the file and line on a read or decompression error (a corrupt
  // or truncated gzip stream), a byte that is not text (binary data, /dev/zero), a line or an input
  // longer than the limits.
  bool next(std::string* line);
  // Number of the line last read (1-based).
  long line_number() const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  void* gz_ = nullptr;   // gzFile
  std::unique_ptr<LineReader> lines_;
};

}  // namespace botlab
