#include "common/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace botlab {
namespace {

std::string errno_text(int err) { return err == 0 ? "unknown error" : std::strerror(err); }

std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

// A name no other writer in this process or another uses at the same time.
std::string temporary_name(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + kPartialSuffix + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

}  // namespace

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
  if (path.empty()) throw FileWriteError("cannot write a file with an empty name");
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  const bool in_place = exists && !S_ISREG(st.st_mode);
  if (in_place && S_ISDIR(st.st_mode)) throw FileWriteError(path + ": cannot write: it is a directory");
  // A symbolic link to a file: replace the file it names, not the link.
  std::string target = path;
  struct stat lst {};
  if (exists && !in_place && ::lstat(path.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode)) {
    char* real = ::realpath(path.c_str(), nullptr);
    if (real != nullptr) {
      target = real;
      std::free(real);
    }
  }
  int fd = -1;
  if (in_place) {
    fd = ::open(path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
    if (fd < 0) fail("cannot open for writing", errno);
  } else {
    temp_ = temporary_name(target);
    rename_to_ = target;
    // Keep the permissions of the file replaced (default 0644 before the umask).
    const mode_t mode = ::stat(path.c_str(), &st) == 0 ? (st.st_mode & 07777) : 0644;
    fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
    if (fd < 0) {
      const int err = errno;
      temp_.clear();
      fail("cannot create a file in " + directory_of(target), err);
    }
  }
  f_ = ::fdopen(fd, "wb");
  if (f_ == nullptr) {
    const int err = errno;
    ::close(fd);
    fail("cannot open for writing", err);
  }
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::fail(const std::string& what, int err) {
  const std::string msg = path_ + ": " + what + ": " + errno_text(err);
  discard();
  throw FileWriteError(msg);
}

void AtomicFile::write(const void* data, std::size_t len) {
  if (f_ == nullptr) throw FileWriteError(path_ + ": write after the file was closed");
  if (len == 0) return;
  errno = 0;
  if (std::fwrite(data, 1, len, f_) != len) fail("write failed", errno);
  bytes_ += static_cast<int64_t>(len);
}

void AtomicFile::commit() {
  if (f_ == nullptr) throw FileWriteError(path_ + ": commit after the file was closed");
  errno = 0;
  if (std::fflush(f_) != 0) fail("write failed", errno);
  // fsync before the rename so that a crash cannot leave the new name on a file whose data never
  // reached the disk. Devices and pipes do not support it (EINVAL / EROFS): only files must.
  if (!temp_.empty() && ::fsync(::fileno(f_)) != 0) fail("cannot flush to disk", errno);
  std::FILE* f = f_;
  f_ = nullptr;
  errno = 0;
  if (std::fclose(f) != 0) {
    const int err = errno;
    fail("cannot close", err);
  }
  if (!temp_.empty()) {
    if (std::rename(temp_.c_str(), rename_to_.c_str()) != 0) fail("cannot rename " + temp_ + " to it", errno);
    temp_.clear();
  }
  committed_ = true;
}

void AtomicFile::discard() noexcept {
  if (f_ != nullptr) {
    std::fclose(f_);
    f_ = nullptr;
  }
  if (!temp_.empty()) {
    std::remove(temp_.c_str());
    temp_.clear();
  }
}

void write_file_atomic(const std::string& path, std::string_view data) {
  AtomicFile f(path);
  f.write(data);
  f.commit();
}

}  // namespace botlab
