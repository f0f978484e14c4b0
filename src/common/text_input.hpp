#pragma once
// THE bounded reader of text inputs (maps, trajectories, relations, CARMEN logs, poses files): every
// line and the whole input have a maximum length, and the first byte that cannot be in a text file
// (NUL or another control character but tab, newline, vertical tab, form feed and carriage return) stops
// the read with an error naming the file, line and byte. So /dev/zero, a binary file or an endless
// stream is refused at once instead of filling the memory, and a failed allocation is reported as an
// error naming the file, never an uncaught std::bad_alloc.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

namespace botlab {

class TextInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TextLimits {
  std::size_t max_line_bytes = std::size_t{1} << 20;  // 1 MiB: far above any line the project writes
  int64_t max_total_bytes = int64_t{1} << 30;         // 1 GiB
};

// Reads up to `cap` bytes into `buf`; returns the count, 0 at the end. Throws on a read error.
using ByteSource = std::function<std::size_t(char* buf, std::size_t cap)>;

// A ByteSource over a file opened with open(2). Throws TextInputError naming the file when it cannot be
// opened or is a directory. `size_hint` (may be null) receives the size of a regular file, else -1.
ByteSource open_text_source(const std::string& path, int64_t* size_hint = nullptr);

class LineReader {
 public:
  // `name` is used in error messages (usually the path).
  LineReader(std::string name, ByteSource source, TextLimits limits = {});
  // Opens `path` (open_text_source).
  explicit LineReader(const std::string& path, TextLimits limits = {});

  // The next line without its '\n' (a trailing '\r' removed). False at the end of the input.
  // Throws TextInputError: non-text byte, line or input too long, read error.
  bool next(std::string* line);
  // Appends the rest of the input (everything after the lines returned so far) to *out, with the
  // same checks; `max_total_bytes` bounds the whole input, lines included.
  void read_rest(std::string* out);
  // Raises or lowers the bound on the whole input (e.g. once a header says how much is to come).
  void set_max_total_bytes(int64_t n) { limits_.max_total_bytes = n; }

  long line_number() const { return line_; }   // of the line last returned (1-based)
  int64_t bytes_read() const { return consumed_; }
  const std::string& name() const { return name_; }

 private:
  bool fill();  // reads another chunk; false at the end
  void check_chunk(const char* p, std::size_t n);
  [[noreturn]] void fail(const std::string& what) const;

  std::string name_;
  ByteSource source_;
  TextLimits limits_;
  std::string buf_;        // bytes read and not yet returned: [pos_, end)
  std::size_t pos_ = 0;
  bool eof_ = false;
  long line_ = 0;          // lines returned
  int64_t consumed_ = 0;   // bytes read from the source
  long scan_line_ = 1;     // line number of the byte being checked (for error messages)
};

// The whole of a text file, bounded by limits.max_total_bytes (and checked like LineReader).
std::string read_text_file(const std::string& path, const TextLimits& limits = {});

// A piece of an input for an error message, in single quotes: printable ASCII as is, every other byte
// (and the backslash) as \xNN, at most `max_chars` characters between the quotes, "..." after when cut. An error must never copy a binary file's
// bytes (or a megabyte token) to the terminal.
std::string quote_excerpt(const std::string& piece, std::size_t max_chars = 24);

}  // namespace botlab
