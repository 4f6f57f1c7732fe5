#pragma once

// Output files that are written whole, all together or not at all, and never through a link or into a special
// file.
//
// An OutputSet stages its files in a private directory that mkdtemp makes inside the output directory (so the
// final renames stay on one filesystem), each created exclusively (O_CREAT | O_EXCL | O_NOFOLLOW, mode 0644
// less the umask) and synced before it is renamed. Its commit checks every target first (not a directory, not
// a FIFO, device or socket, nor a link to one, replaceable by this user), then renames the files into place
// with SIGINT, SIGTERM and SIGHUP blocked; should a rename still fail, the files already renamed are put
// back. An OutputSet that is destroyed uncommitted (an exception, an early return) removes what it staged and
// the directories that it created, so a command that fails leaves the output directory as it was.

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace tentacles::io {

class OutputSet {
 public:
  enum class MissingDirectory {
    refuse,  // the directory must exist (an output file named by the user: its folder is not made up)
    create,  // created with its missing parents on the first add(), removed again unless committed
  };

  /// The files `names` (plain names, no '/') in `directory`. Checks at once, creating nothing, that the
  /// directory exists or can be made and that each target could be replaced; throws std::runtime_error naming
  /// the path otherwise, so that a long command fails before its work rather than after it.
  OutputSet(std::filesystem::path directory, std::vector<std::string> names, MissingDirectory missing);
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  /// Removes the staged files, the staging directory and the directories it created, unless committed.
  ~OutputSet();

  /// Writes one of the names' content into the staging directory (made on the first call). Throws
  /// std::runtime_error naming the final path when it cannot (a full disk, for one).
  void add(std::string_view name, std::string_view content);
  /// Checks every target, then renames every staged file into place. Throws std::runtime_error naming the
  /// path, with nothing replaced, when a target cannot be replaced; std::logic_error when a name was never
  /// added.
  void commit();

  const std::filesystem::path& directory() const;
  /// The final path of one of the names.
  std::filesystem::path path_of(std::string_view name) const;

  struct State;

 private:
  std::unique_ptr<State> state_;
};

/// Throws std::runtime_error naming `path` unless a regular file may take its place: refuses a directory and
/// a special file (a FIFO, a character or block device, a socket, or a symbolic link to one). A missing path,
/// a regular file and a link to one pass (a link is replaced, never followed).
void check_output_target(const std::filesystem::path& path);

/// For a thread that handles SIGINT, SIGTERM or SIGHUP and is about to _exit: removes what every uncommitted
/// OutputSet of the process staged and the directories they created. Keeps the sets' lock, so that no other
/// thread can add or commit afterwards. Returns how many sets had been committed before it.
int abandon_outputs_before_exit();

}  // namespace tentacles::io
