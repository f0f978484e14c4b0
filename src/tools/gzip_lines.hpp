#pragma once
// Reads a text file line by line, gzip-compressed or not (zlib reads plain files transparently).
#include <string>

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
  // or truncated gzip stream).
  bool next(std::string* line);
  // Number of the line last read (1-based).
  long line_number() const { return line_number_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  void* gz_ = nullptr;   // gzFile
  long line_number_ = 0;
};

}  // namespace botlab
