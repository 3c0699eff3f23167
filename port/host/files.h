// files.h - what demsim reads and writes may be: every open of an input or an output
// goes through these checks, so a directory, a device or a symlink is named as such
// instead of being read forever, truncated, or replaced.
//
// Inputs (init=, .exp files, sidecars): a regular file, or a stream (pipe, terminal,
// /dev/stdin), of text: a NUL byte ends the read with an error (/dev/zero, a binary
// file), and so does a size beyond kInputLimit. Checkpoints: regular files only.
// Stream outputs (series=, discs=, stress=, contacts=): a new or regular file
// (truncated), a pipe or a character device (a terminal, /dev/null). Replaced files
// (checkpoints, the replay sidecar FILE.run): a new or regular file, never a symlink,
// written as FILE.tmp in the same directory and renamed over it.
#ifndef DEMSIM_FILES_H
#define DEMSIM_FILES_H

#include <cstdint>
#include <string>

namespace demsim {

constexpr uint64_t kInputLimit = uint64_t{1} << 32;  // 4 GiB: more than any input demsim writes

enum class InputKind { Text, Binary };

// Reads a whole input into out; returns "" or the reason ("is a directory", "holds a NUL
// byte at byte 0: not a text file", ...). Binary inputs must be regular files.
std::string read_input(const std::string& path, std::string& out, InputKind kind);

// Why path cannot take a stream output, or "" (see the file comment).
std::string stream_output_problem(const std::string& path);

// Why path cannot be replaced by write_file_atomic, or "".
std::string replace_problem(const std::string& path);

// Writes bytes to path atomically: path.tmp, flushed and (sync) fsync'ed, then renamed
// over path (replace_problem first). Returns "" or the reason (path.tmp is then removed).
std::string write_file_atomic(const std::string& path, const std::string& bytes, bool sync = true);

// Whether the open descriptor fd is a regular file.
bool is_regular_fd(int fd);

}  // namespace demsim

#endif
