#pragma once
/// @file
/// Two helpers of the all-or-nothing output layer (garrt/io/atomic_file.hpp), kept in their own
/// header: how two output paths are compared, and a file removed by the run's OutputTransaction.

#include <filesystem>
#include <string>

namespace garrt::io {

/// The descriptor N of this process that `target` names, or −1: the path, its symbolic links
/// followed one at a time, reaches an entry N of the process's own descriptor directory —
/// /proc/self/fd, /proc/thread-self/fd, /proc/<pid>/fd or /proc/<pid>/task/<tid>/fd, recognised
/// by resolving the entry's directory canonically (so /dev/stdout, /dev/fd/1 through the link
/// /dev/fd → /proc/self/fd, and links to these are found too). Whether N is open is not checked.
int named_descriptor(const std::filesystem::path& target);

/// The file an output path names, as two outputs are compared: symbolic links followed, then
/// absolute and std::filesystem::weakly_canonical (lexically normal, links of the existing parents
/// resolved), so "n.json", "./n.json", "$PWD/n.json" and "dir/../n.json" give one key whether or
/// not the file exists yet. OutputTransaction refuses two outputs of one key; the tools check
/// their output options with it before any work (tools/tool_common.hpp, check_outputs). A path
/// naming an open descriptor (named_descriptor) gives the file the descriptor is open on, as the
/// kernel names it (so `-o /dev/stdout --trace log.txt` with stdout on log.txt is one file, and
/// /dev/stdout and /dev/fd/1 are one output); on a pipe or socket, "/proc/<pid>/fd/pipe:[N]".
std::filesystem::path output_identity(const std::filesystem::path& target);

/// Whether AtomicFile writes `target` straight through rather than replacing a file: a descriptor
/// of the process (named_descriptor), or an existing device, FIFO or socket (links followed). Two
/// such outputs of one run, even on one pipe or terminal (`-o /dev/stdout --trace /dev/stderr`
/// with `2>&1`), are written one after the other and lose nothing.
bool written_through(const std::filesystem::path& target);

/// Why AtomicFile could not put a file at `target`, as far as can be seen before writing it: "is a
/// directory", "is in a directory that does not exist ('<dir>')" or "is in '<dir>', which is not a
/// directory" (symbolic links followed as AtomicFile follows them, so a dangling link names the
/// directory of the file it points to), "is in '<dir>', where no file can be created (<reason>)"
/// (the process may not create or rename entries there: permission, a read-only file system),
/// "cannot be written (<reason>)" for an existing file, device or FIFO the process may not open
/// for writing (a 0444 file as its owner: the shell's `>` refuses it too), or for a path
/// naming a descriptor of the process (named_descriptor) "names standard output, which is closed",
/// "names file descriptor 7, which is not open" or "..., which is open for reading only"; empty
/// when the file may be written. Permissions are those of the effective user (root passes them).
/// A full disk or quota shows only when the file is written. The tools check their output options
/// with it before any work (tools/tool_common.hpp, check_outputs).
std::string output_file_problem(const std::filesystem::path& target);

/// Removes the regular file `target` names, or the symbolic link it is (never the file a link points
/// to, which may lie anywhere), as part of the innermost open
/// OutputTransaction of this thread: in its commit(), with the files it puts in place, and put
/// back when that commit rolls back; a target that does not exist or is not a regular file is left
/// alone. Without an open transaction the file is removed at once.
/// @throws InvalidArgument for an empty path; from the transaction's commit(), InvalidArgument
///         when one of its outputs names the same file.
/// @throws IoError when the file cannot be removed (at once, or in the transaction's commit()).
void remove_on_commit(const std::filesystem::path& target);

}  // namespace garrt::io
