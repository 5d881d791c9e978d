// LD_PRELOAD shim for autochaird in tests: makes writes to files in one folder fail as a
// read-only (or full) file system would, while the process runs. A running server keeps its
// database files open, so neither chmod nor a read-only remount (EBUSY while files are open
// for writing) can take the folder away from it; this does what the kernel does after an
// emergency remount-ro: every write through an open file fails.
//
//   AUTOCHAIR_FAULT_DIR   the folder whose files fail (prefix of the file's path)
//   AUTOCHAIR_FAULT_FILE  while this file exists, writes fail; its first byte picks the errno:
//                         'R' EROFS (default), 'F' ENOSPC
//
// Only regular files under the folder are touched: logs on pipes or elsewhere keep working.
#include <dlfcn.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

// The errno a write to `fd` should fail with, or 0 to let it through.
int Fault(int fd) {
  const char* flag = std::getenv("AUTOCHAIR_FAULT_FILE");
  const char* dir = std::getenv("AUTOCHAIR_FAULT_DIR");
  if (!flag || !dir || *dir == '\0') return 0;
  const int saved = errno;
  int result = 0;
  const int flag_fd = ::open(flag, O_RDONLY | O_CLOEXEC);
  if (flag_fd >= 0) {
    char kind = 'R';
    if (::read(flag_fd, &kind, 1) != 1) kind = 'R';
    ::close(flag_fd);
    struct stat st {};
    char link[64];
    char target[4096];
    std::snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
    const ssize_t n = ::readlink(link, target, sizeof target - 1);
    if (n > 0 && ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) {
      target[n] = '\0';
      if (std::strncmp(target, dir, std::strlen(dir)) == 0) result = kind == 'F' ? ENOSPC : EROFS;
    }
  }
  errno = saved;
  return result;
}

template <typename F>
F Next(const char* name) {
  return reinterpret_cast<F>(::dlsym(RTLD_NEXT, name));
}

}  // namespace

extern "C" {

ssize_t write(int fd, const void* buf, size_t count) {
  static auto real = Next<ssize_t (*)(int, const void*, size_t)>("write");
  if (const int e = Fault(fd)) {
    errno = e;
    return -1;
  }
  return real(fd, buf, count);
}

ssize_t pwrite64(int fd, const void* buf, size_t count, off64_t offset) {
  static auto real = Next<ssize_t (*)(int, const void*, size_t, off64_t)>("pwrite64");
  if (const int e = Fault(fd)) {
    errno = e;
    return -1;
  }
  return real(fd, buf, count, offset);
}

ssize_t pwrite(int fd, const void* buf, size_t count, off_t offset) {
  static auto real = Next<ssize_t (*)(int, const void*, size_t, off_t)>("pwrite");
  if (const int e = Fault(fd)) {
    errno = e;
    return -1;
  }
  return real(fd, buf, count, offset);
}

int ftruncate64(int fd, off64_t length) noexcept {
  static auto real = Next<int (*)(int, off64_t)>("ftruncate64");
  if (const int e = Fault(fd)) {
    errno = e;
    return -1;
  }
  return real(fd, length);
}

int ftruncate(int fd, off_t length) noexcept {
  static auto real = Next<int (*)(int, off_t)>("ftruncate");
  if (const int e = Fault(fd)) {
    errno = e;
    return -1;
  }
  return real(fd, length);
}

}  // extern "C"
