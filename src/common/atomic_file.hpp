#pragma once
// THE way botlab writes an output file: the bytes go to a temporary file in the same directory, every
// write is checked, the file is flushed, fsync'ed and closed (each checked), then renamed over the final
// name. A reader therefore sees the old file or the whole new one, never a half-written one (rename(2)
// is atomic within a file system), and a full disk is an error, never an empty file with exit status 0.
// A target that exists and is not a regular file (/dev/null, /dev/full, a FIFO, /dev/stdout) is written
// in place, with the same checks: a device must never be replaced by a file.
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

namespace botlab {

// Every failure names the path and the system's reason (errno text).
class FileWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Streaming form, for outputs written piece by piece (LCM logs). Nothing appears under `path` until
// commit(); destroying an uncommitted file removes the temporary.
class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(const void* data, std::size_t len);
  void write(std::string_view s) { write(s.data(), s.size()); }
  // Flush, fsync, close and rename. Throws FileWriteError; after a failure the temporary is removed.
  void commit();
  // Removes the temporary without touching `path` (no-op after commit()).
  void discard() noexcept;

  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return temp_; }  // empty when written in place
  bool committed() const { return committed_; }
  int64_t bytes_written() const { return bytes_; }

 private:
  [[noreturn]] void fail(const std::string& what, int err);
  std::string path_;
  std::string temp_;
  std::string rename_to_;  // path_, or the file a symbolic link at path_ names
  std::FILE* f_ = nullptr;
  bool committed_ = false;
  int64_t bytes_ = 0;
};

// Writes `data` as the whole content of `path` atomically. Throws FileWriteError.
void write_file_atomic(const std::string& path, std::string_view data);

// Temporaries are named "<name>.partial-<pid>-<n>" beside the target (a killed writer leaves one under
// that name, never under the target's).
constexpr const char* kPartialSuffix = ".partial-";

}  // namespace botlab
