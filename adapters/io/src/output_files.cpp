#include "tentacles/io/output_files.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <system_error>

#include "tentacles/io/files.hpp"

namespace tentacles::io {

namespace {

std::runtime_error cannot_write(const std::filesystem::path& path, std::string_view why) {
  return std::runtime_error(fmt::format("{}: cannot write: {}", path.string(), why));
}

std::string_view errno_text() {
  return std::strerror(errno);
}

// What a file that a regular file must not replace is, or empty when it may be replaced.
std::string_view special_kind(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return {};
}

// Every set not yet committed, so that a signal handler can remove what they staged. One lock serialises each
// change of a staging directory with that removal.
std::mutex registry_mutex;
std::vector<OutputSet::State*> open_sets;
int committed_sets = 0;

void close_quietly(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

// Blocks the signals that end the tool for as long as it lives, in the calling thread.
class SignalBlock {
 public:
  SignalBlock() {
    sigset_t set;
    sigemptyset(&set);
    for (int signal : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&set, signal);
    pthread_sigmask(SIG_BLOCK, &set, &previous_);
  }
  SignalBlock(const SignalBlock&) = delete;
  SignalBlock& operator=(const SignalBlock&) = delete;
  ~SignalBlock() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }

 private:
  sigset_t previous_;
};

void write_all(int fd, std::string_view content) {
  while (!content.empty()) {
    const ::ssize_t written = ::write(fd, content.data(), content.size());
    if (written < 0) {
      if (errno == EINTR) continue;
      throw std::system_error(errno, std::generic_category());
    }
    content.remove_prefix(static_cast<std::size_t>(written));
  }
}

}  // namespace

struct OutputSet::State {
  std::filesystem::path directory;
  std::vector<std::string> names;
  MissingDirectory missing;
  std::filesystem::path existing_ancestor;     // the directory itself once it exists
  std::vector<std::filesystem::path> created;  // directories this set made, outermost first
  std::filesystem::path staging;               // empty until the first add()
  int directory_fd = -1, staging_fd = -1;
  std::vector<std::string> staged;  // names in the staging directory, backups included
  std::vector<bool> added;          // per name
  bool committed = false;

  // Removes the staged files, the staging directory and the directories made for it. Needs the registry's
  // lock.
  void remove_staged() {
    for (const std::string& name : staged) ::unlinkat(staging_fd, name.c_str(), 0);
    staged.clear();
    if (!staging.empty()) ::rmdir(staging.c_str());
    staging.clear();
    close_quietly(staging_fd);
    close_quietly(directory_fd);
    for (auto it = created.rbegin(); it != created.rend(); ++it) ::rmdir(it->c_str());
    created.clear();
  }

  void unregister() {
    open_sets.erase(std::remove(open_sets.begin(), open_sets.end(), this), open_sets.end());
  }

  // Makes the output directory (and its missing parents) and the staging directory. Needs the lock.
  void prepare_staging() {
    if (!staging.empty()) return;
    if (std::find(open_sets.begin(), open_sets.end(), this) == open_sets.end()) open_sets.push_back(this);
    std::vector<std::filesystem::path> missing_parts;
    for (std::filesystem::path p = directory; p != existing_ancestor; p = p.parent_path()) {
      missing_parts.push_back(p);
      if (!p.has_parent_path()) break;
    }
    for (auto it = missing_parts.rbegin(); it != missing_parts.rend(); ++it) {
      if (::mkdir(it->c_str(), 0777) == 0) {
        created.push_back(*it);
      } else if (errno != EEXIST) {
        throw cannot_write(*it, fmt::format("cannot create the directory: {}", errno_text()));
      }
    }
    directory_fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (directory_fd < 0) throw cannot_write(directory, errno_text());
    std::string pattern = (directory / ".tentacles-staging-XXXXXX").string();
    if (!::mkdtemp(pattern.data()))
      throw cannot_write(directory, fmt::format("cannot create a staging directory: {}", errno_text()));
    staging = pattern;
    staging_fd = ::open(staging.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (staging_fd < 0) throw cannot_write(staging, errno_text());
  }

  std::size_t index_of(std::string_view name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw std::logic_error(fmt::format("OutputSet: {} is not one of its names", name));
    return static_cast<std::size_t>(it - names.begin());
  }
};

void check_output_target(const std::filesystem::path& path) {
  struct stat info {};
  if (::lstat(path.c_str(), &info) != 0) {
    if (errno == ENOENT) return;
    throw cannot_write(path, errno_text());
  }
  if (S_ISDIR(info.st_mode)) throw cannot_write(path, "is a directory");
  if (const auto kind = special_kind(info.st_mode); !kind.empty())
    throw cannot_write(path, fmt::format("is {}, not a regular file: it is not replaced", kind));
  struct stat target {};
  if (S_ISLNK(info.st_mode) && ::stat(path.c_str(), &target) == 0) {
    if (const auto kind = special_kind(target.st_mode); !kind.empty())
      throw cannot_write(
          path, fmt::format("is a symbolic link to {}, not a regular file: it is not replaced", kind));
  }
}

OutputSet::OutputSet(std::filesystem::path directory, std::vector<std::string> names,
                     MissingDirectory missing)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  // "out/" is "out": a trailing slash would make the walk up the path below see an empty last part.
  std::string text = directory.string();
  while (text.size() > 1 && text.back() == '/') text.pop_back();
  directory = text.empty() ? "." : text;
  s.directory = std::move(directory);
  s.names = std::move(names);
  s.missing = missing;
  s.added.assign(s.names.size(), false);
  for (std::size_t i = 0; i < s.names.size(); ++i) {
    const std::string& name = s.names[i];
    if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
        std::find(s.names.begin(), s.names.begin() + static_cast<std::ptrdiff_t>(i), name) !=
            s.names.begin() + static_cast<std::ptrdiff_t>(i))
      throw std::logic_error(fmt::format("OutputSet: bad or repeated file name \"{}\"", name));
  }
  // The nearest part of the path that exists must be a directory that this user may write in. Errors name the
  // file when there is one, else the directory, and the part of the path at fault.
  const std::filesystem::path subject = s.names.size() == 1 ? s.directory / s.names[0] : s.directory;
  const auto fault = [&](const std::filesystem::path& part, std::string_view why) {
    return cannot_write(subject,
                        part == subject ? std::string(why) : fmt::format("{}: {}", part.string(), why));
  };
  std::filesystem::path p = s.directory;
  while (true) {
    struct stat info {};
    if (::stat(p.c_str(), &info) == 0) {
      if (!S_ISDIR(info.st_mode)) throw fault(p, "not a directory");
      break;
    }
    // ENOTDIR: a part further up is a file, which the next turns name.
    if (errno != ENOENT && errno != ENOTDIR) throw fault(p, errno_text());
    if (errno == ENOENT && missing == MissingDirectory::refuse) throw fault(p, "no such directory");
    p = p.has_parent_path() && p.parent_path() != p ? p.parent_path() : std::filesystem::path(".");
  }
  if (::access(p.c_str(), W_OK | X_OK) != 0) throw fault(p, errno_text());
  s.existing_ancestor = p;
  if (p == s.directory)
    for (const std::string& name : s.names) check_output_target(s.directory / name);
}

OutputSet::~OutputSet() {
  const std::lock_guard lock(registry_mutex);
  if (!state_->committed) state_->remove_staged();
  state_->unregister();
}

const std::filesystem::path& OutputSet::directory() const {
  return state_->directory;
}

std::filesystem::path OutputSet::path_of(std::string_view name) const {
  return state_->directory / state_->names[state_->index_of(name)];
}

void OutputSet::add(std::string_view name, std::string_view content) {
  State& s = *state_;
  const std::size_t index = s.index_of(name);
  const std::filesystem::path path = s.directory / s.names[index];
  if (s.added[index]) throw std::logic_error(fmt::format("OutputSet: {} added twice", path.string()));
  if (s.committed) throw std::logic_error(fmt::format("OutputSet: {} added after the commit", path.string()));
  int fd = -1;
  {
    const std::lock_guard lock(registry_mutex);
    s.prepare_staging();
    fd = ::openat(s.staging_fd, s.names[index].c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC,
                  0644);
    if (fd < 0) throw cannot_write(path, errno_text());
    s.staged.push_back(s.names[index]);
  }
  s.added[index] = true;
  try {
    write_all(fd, content);
    if (::fsync(fd) != 0) throw std::system_error(errno, std::generic_category());
  } catch (const std::system_error& error) {
    ::close(fd);
    throw cannot_write(path, std::strerror(error.code().value()));
  }
  if (::close(fd) != 0) throw cannot_write(path, errno_text());
}

void OutputSet::commit() {
  State& s = *state_;
  for (std::size_t i = 0; i < s.names.size(); ++i)
    if (!s.added[i])
      throw std::logic_error(
          fmt::format("OutputSet: {} was never added", (s.directory / s.names[i]).string()));
  if (s.committed) return;
  const SignalBlock blocked;
  const std::lock_guard lock(registry_mutex);
  if (s.names.empty()) {
    s.committed = true;
    return;
  }

  // Every check before the first rename, so that a target that cannot be replaced replaces nothing.
  struct stat directory_info {};
  if (::fstat(s.directory_fd, &directory_info) != 0) throw cannot_write(s.directory, errno_text());
  const bool sticky = (directory_info.st_mode & S_ISVTX) != 0;
  std::vector<bool> existed(s.names.size(), false), backed_up(s.names.size(), false);
  for (std::size_t i = 0; i < s.names.size(); ++i) {
    const std::filesystem::path path = s.directory / s.names[i];
    check_output_target(path);
    struct stat info {};
    if (::fstatat(s.directory_fd, s.names[i].c_str(), &info, AT_SYMLINK_NOFOLLOW) != 0) continue;
    existed[i] = true;
    // In a sticky directory (/tmp) only the owner of a file, or of the directory, may replace it.
    if (sticky && info.st_uid != ::geteuid() && directory_info.st_uid != ::geteuid() && ::geteuid() != 0)
      throw cannot_write(path, "owned by another user in a sticky directory: it cannot be replaced");
    // A second name for the file being replaced, so that a failed rename further on can put it back.
    const std::string backup = ".previous-" + s.names[i];
    if (::linkat(s.directory_fd, s.names[i].c_str(), s.staging_fd, backup.c_str(), 0) == 0) {
      s.staged.push_back(backup);
      backed_up[i] = true;
    }
  }
  for (std::size_t i = 0; i < s.names.size(); ++i) {
    if (::renameat(s.staging_fd, s.names[i].c_str(), s.directory_fd, s.names[i].c_str()) == 0) continue;
    const int failure = errno;
    // Undo the renames so far: put back what they replaced, remove what they added. (A replaced file with no
    // second name stays replaced: its old content is gone.)
    for (std::size_t j = 0; j < i; ++j) {
      const std::string backup = ".previous-" + s.names[j];
      if (backed_up[j])
        ::renameat(s.staging_fd, backup.c_str(), s.directory_fd, s.names[j].c_str());
      else if (!existed[j])
        ::unlinkat(s.directory_fd, s.names[j].c_str(), 0);
    }
    throw cannot_write(s.directory / s.names[i], std::strerror(failure));
  }
  // The renames themselves reach the disk with the directory.
  ::fsync(s.directory_fd);
  s.staged.erase(std::remove_if(s.staged.begin(), s.staged.end(),
                                [&](const std::string& name) {
                                  return std::find(s.names.begin(), s.names.end(), name) != s.names.end();
                                }),
                 s.staged.end());
  s.created.clear();  // they hold the outputs now
  s.remove_staged();
  s.committed = true;
  ++committed_sets;
  s.unregister();
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  const std::string name = path.filename().string();
  if (name.empty() || name == "." || name == "..") throw cannot_write(path, "not a file name");
  OutputSet set(path.parent_path(), {name}, OutputSet::MissingDirectory::refuse);
  set.add(name, content);
  set.commit();
}

int abandon_outputs_before_exit() {
  registry_mutex.lock();  // never unlocked: the process ends
  for (OutputSet::State* s : open_sets) s->remove_staged();
  open_sets.clear();
  return committed_sets;
}

}  // namespace tentacles::io
