// files.cpp - what demsim reads and writes may be (files.h).
#include "files.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace demsim {
namespace {

const char* kind_of(mode_t m) {
  if (S_ISDIR(m)) return "is a directory";
  if (S_ISBLK(m)) return "is a block device";
  if (S_ISSOCK(m)) return "is a socket";
  if (S_ISLNK(m)) return "is a symbolic link";
  if (S_ISCHR(m)) return "is a character device";
  if (S_ISFIFO(m)) return "is a pipe";
  return "is not a regular file";
}

std::string dir_of(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
}

void fsync_dir_of(const std::string& path) {
  const int fd = ::open(dir_of(path).c_str(), O_RDONLY);
  if (fd < 0) return;
  (void)fsync(fd);  // best effort: the rename is durable once the directory is
  ::close(fd);
}

bool write_all(int fd, const char* p, size_t n) {
  while (n > 0) {
    const ssize_t k = ::write(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<size_t>(k);
  }
  return true;
}

}  // namespace

bool is_regular_fd(int fd) {
  struct stat st;
  return fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
}

std::string read_input(const std::string& path, std::string& out, InputKind kind) {
  out.clear();
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::strerror(errno);
  struct stat st;
  if (fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    return std::strerror(e);
  }
  const bool stream = S_ISFIFO(st.st_mode) || S_ISCHR(st.st_mode);
  if (!S_ISREG(st.st_mode) && !(stream && kind == InputKind::Text)) {
    ::close(fd);
    return std::string(kind_of(st.st_mode)) + (kind == InputKind::Text ? " (not a file or a pipe)" : " (not a regular file)");
  }
  std::string why;
  char buf[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, buf, sizeof buf);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      why = std::strerror(errno);
      break;
    }
    if (got == 0) break;
    if (kind == InputKind::Text) {
      const void* nul = std::memchr(buf, 0, static_cast<size_t>(got));
      if (nul) {
        why = "holds a NUL byte at byte " +
              std::to_string(out.size() + static_cast<size_t>(static_cast<const char*>(nul) - buf)) +
              ": not a text file";
        break;
      }
    }
    if (out.size() + static_cast<size_t>(got) > kInputLimit) {
      why = "larger than " + std::to_string(kInputLimit >> 30) + " GiB";
      break;
    }
    out.append(buf, static_cast<size_t>(got));
  }
  ::close(fd);
  if (!why.empty()) out.clear();
  return why;
}

std::string stream_output_problem(const std::string& path) {
  struct stat st;
  if (stat(path.c_str(), &st) != 0) return "";  // absent (created), or open() says why
  if (S_ISREG(st.st_mode) || S_ISFIFO(st.st_mode) || S_ISCHR(st.st_mode)) return "";
  return std::string(kind_of(st.st_mode)) + " (an output goes to a file, a pipe or a terminal)";
}

std::string replace_problem(const std::string& path) {
  if (path.empty() || path.back() == '/') return "names a directory";
  for (const std::string& p : {path, path + ".tmp"}) {
    struct stat st;
    if (lstat(p.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
      return p + " " + kind_of(st.st_mode) + " (it would be replaced by a regular file: remove it or name another)";
    }
  }
  const std::string dir = dir_of(path);
  if (access(dir.c_str(), W_OK) != 0) return "directory " + dir + ": " + std::strerror(errno);
  return "";
}

std::string write_file_atomic(const std::string& path, const std::string& bytes, bool sync) {
  const std::string problem = replace_problem(path);
  if (!problem.empty()) return problem;
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0) return tmp + ": cannot open for writing: " + std::strerror(errno);
  bool ok = is_regular_fd(fd) && write_all(fd, bytes.data(), bytes.size());
  if (sync) ok = fsync(fd) == 0 && ok;
  const int e = errno;
  ok = ::close(fd) == 0 && ok;
  if (!ok) {
    std::remove(tmp.c_str());
    return tmp + ": write error: " + std::strerror(e);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e2 = errno;
    std::remove(tmp.c_str());
    return path + ": cannot rename " + tmp + " to it: " + std::strerror(e2);
  }
  if (sync) fsync_dir_of(path);
  return "";
}

}  // namespace demsim
