#include "stsp/io/output_file.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <mutex>
#include <ostream>
#include <streambuf>
#include <vector>

#include "stsp/core/error.hpp"

namespace stsp {

namespace fs = std::filesystem;

namespace {

// ------------------------------------------------ temporary files and signals

// A signal handler can reach nothing but process-wide state, so the paths of
// the live temporary files are kept in a fixed table of slots, claimed and
// released with atomic operations only (no allocation, no lock).
enum SlotState : int { kFree, kFilling, kLive, kClaimed };
struct TempSlot {
  std::atomic<int> state{kFree};
  std::array<char, PATH_MAX> path{};
};
static_assert(std::atomic<int>::is_always_lock_free);
std::array<TempSlot, 64> g_temp_slots;
constexpr int kCleanupSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};

// Files written in place at their end (Mode::Append, the resumable scan
// files): the length up to the end of the last complete flush, to which a
// signal cuts the file back, so that it never ends in half a record.
struct AppendSlot {
  std::atomic<int> state{kFree};
  std::atomic<int> fd{-1};
  std::atomic<off_t> complete{0};
};
static_assert(std::atomic<off_t>::is_always_lock_free);
std::array<AppendSlot, 16> g_append_slots;

extern "C" void remove_temporaries_and_reraise(int sig) {
  const int saved = errno;
  for (auto& s : g_temp_slots) {
    int live = kLive;
    if (s.state.compare_exchange_strong(live, kClaimed)) ::unlink(s.path.data());
  }
  for (auto& s : g_append_slots) {
    int live = kLive;
    if (s.state.compare_exchange_strong(live, kClaimed))
      (void)::ftruncate(s.fd.load(), s.complete.load());
  }
  errno = saved;
  // SA_RESETHAND restored the default action; the signal is blocked until
  // the handler returns, and then ends the process as it would have.
  ::raise(sig);
}

void install_cleanup_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : kCleanupSignals) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) != 0) continue;
      // An ignored signal stays ignored (nohup, background jobs), and a
      // handler someone else installed is theirs.
      if ((old.sa_flags & SA_SIGINFO) || old.sa_handler != SIG_DFL) continue;
      struct sigaction sa {};
      sa.sa_handler = remove_temporaries_and_reraise;
      sa.sa_flags = SA_RESETHAND;
      sigemptyset(&sa.sa_mask);
      for (int other : kCleanupSignals) sigaddset(&sa.sa_mask, other);
      ::sigaction(sig, &sa, nullptr);
    }
  });
}

// Blocks the cleanup signals while it lives: a signal between creating a
// temporary file and registering its path would leave the file behind;
// blocked, it arrives once the path is registered, and the handler removes it.
class CleanupSignalsBlocked {
 public:
  CleanupSignalsBlocked() {
    sigset_t s;
    sigemptyset(&s);
    for (int sig : kCleanupSignals) sigaddset(&s, sig);
    ::pthread_sigmask(SIG_BLOCK, &s, &old_);
  }
  ~CleanupSignalsBlocked() { ::pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  CleanupSignalsBlocked(const CleanupSignalsBlocked&) = delete;
  CleanupSignalsBlocked& operator=(const CleanupSignalsBlocked&) = delete;

 private:
  sigset_t old_;
};

// -1 if the path does not fit or every slot is taken: the file is then only
// removed by the next run on its target.
int register_temporary(const std::string& path) {
  install_cleanup_handlers();
  if (path.size() >= PATH_MAX) return -1;
  for (std::size_t i = 0; i < g_temp_slots.size(); ++i) {
    auto& s = g_temp_slots[i];
    int expected = kFree;
    if (!s.state.compare_exchange_strong(expected, kFilling)) continue;
    std::memcpy(s.path.data(), path.c_str(), path.size() + 1);
    s.state.store(kLive);
    return static_cast<int>(i);
  }
  return -1;
}

int register_append(int fd) {
  install_cleanup_handlers();
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return -1;
  for (std::size_t i = 0; i < g_append_slots.size(); ++i) {
    auto& s = g_append_slots[i];
    int expected = kFree;
    if (!s.state.compare_exchange_strong(expected, kFilling)) continue;
    s.fd.store(fd);
    s.complete.store(st.st_size);
    s.state.store(kLive);
    return static_cast<int>(i);
  }
  return -1;
}

void mark_append_complete(int slot, int fd) {
  if (slot < 0) return;
  const off_t end = ::lseek(fd, 0, SEEK_END);
  if (end >= 0) g_append_slots[static_cast<std::size_t>(slot)].complete.store(end);
}

void release_append(int slot) {
  if (slot < 0) return;
  int live = kLive;
  g_append_slots[static_cast<std::size_t>(slot)].state.compare_exchange_strong(live, kFree);
}

void release_temporary(int slot) {
  if (slot < 0) return;
  int live = kLive;
  g_temp_slots[static_cast<std::size_t>(slot)].state.compare_exchange_strong(live, kFree);
}

std::string temp_prefix(const std::string& filename) { return "." + filename + ".tmp-"; }
constexpr std::size_t kTempSuffix = 6;  // mkstemp's XXXXXX

// Temporary files of `filename` in `dir` that nobody holds locked were left
// by a run that was killed before it could remove them.
void remove_stale_temporaries(const fs::path& dir, const std::string& filename) {
  const std::string prefix = temp_prefix(filename);
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.size() != prefix.size() + kTempSuffix || n.compare(0, prefix.size(), prefix) != 0)
      continue;
    const int fd = ::open(it->path().c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) continue;
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && ::flock(fd, LOCK_EX | LOCK_NB) == 0)
      ::unlink(it->path().c_str());
    ::close(fd);
  }
}

// ------------------------------------------------ the target

[[noreturn]] void refuse(const std::string& given, const std::string& reason) {
  throw InputError(fmt::format("cannot write output file '{}': {}", given, reason));
}

enum class Kind { Missing, Regular, Special, Directory };
struct Target {
  Kind kind;
  fs::path path;     // what is opened: the file a link names, or the link to a device
  mode_t mode = 0;   // of an existing regular file
};

// Follows symbolic links to what `given` names. A link to a device node
// (/dev/stdout, /proc/self/fd/N) is opened through the link, whose text may
// not be a path.
Target resolve(const std::string& given) {
  fs::path p = given;
  for (int hop = 0; hop < 40; ++hop) {
    struct stat ls {};
    if (::lstat(p.c_str(), &ls) != 0) {
      if (errno == ENOENT) return {Kind::Missing, p};
      refuse(given, std::strerror(errno));
    }
    if (S_ISLNK(ls.st_mode)) {
      struct stat st {};
      if (::stat(p.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
        return {S_ISDIR(st.st_mode) ? Kind::Directory : Kind::Special, p};
      std::array<char, PATH_MAX> buf{};
      const ssize_t n = ::readlink(p.c_str(), buf.data(), buf.size() - 1);
      if (n < 0) refuse(given, std::strerror(errno));
      const fs::path link(std::string(buf.data(), static_cast<std::size_t>(n)));
      p = link.is_absolute() ? link : p.parent_path() / link;
      continue;
    }
    if (S_ISDIR(ls.st_mode)) return {Kind::Directory, p};
    if (S_ISREG(ls.st_mode)) return {Kind::Regular, p, ls.st_mode};
    return {Kind::Special, p};
  }
  refuse(given, "too many levels of symbolic links");
}

fs::path directory_of(const fs::path& p) { return p.has_parent_path() ? p.parent_path() : "."; }

// A regular or new file is written beside its target: the directory must
// exist and take a new file, which only creating one proves (permissions,
// read-only mounts, quotas, /proc).
struct Temp {
  int fd = -1;
  std::string path;
  int slot = -1;
};

Temp create_temporary(const Target& t, const std::string& given) {
  const fs::path dir = directory_of(t.path);
  struct stat ds {};
  if (::stat(dir.c_str(), &ds) != 0)
    refuse(given, errno == ENOENT ? fmt::format("directory '{}' does not exist", dir.string())
                                  : std::string(std::strerror(errno)));
  if (!S_ISDIR(ds.st_mode)) refuse(given, fmt::format("'{}' is not a directory", dir.string()));
  if (t.kind == Kind::Regular && ::access(t.path.c_str(), W_OK) != 0)
    refuse(given, std::strerror(errno));
  const std::string filename = t.path.filename().string();
  remove_stale_temporaries(dir, filename);
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string templ = (dir / (temp_prefix(filename) + std::string(kTempSuffix, 'X'))).string();
    install_cleanup_handlers();
    Temp tmp;
    {
      const CleanupSignalsBlocked blocked;
      const int fd = ::mkostemp(templ.data(), O_CLOEXEC);
      if (fd < 0) refuse(given, std::strerror(errno));
      tmp = Temp{fd, templ, register_temporary(templ)};
    }
    const int fd = tmp.fd;
    // The lock marks the file as alive. A cleaner may have taken the new
    // file for a stale one in the instant before it was locked; then it is
    // gone and another name is tried.
    struct stat st {};
    if (::flock(fd, LOCK_EX) == 0 && ::fstat(fd, &st) == 0 && st.st_nlink > 0) {
      ::fchmod(fd, t.kind == Kind::Regular ? (t.mode & 07777) : 0644);
      return tmp;
    }
    ::close(fd);
    release_temporary(tmp.slot);
  }
  refuse(given, "no temporary file could be created beside it");
}

void remove_temporary(Temp& t) {
  if (t.fd >= 0) ::close(t.fd);
  if (!t.path.empty()) ::unlink(t.path.c_str());
  release_temporary(t.slot);
  t = Temp{};
}

bool is_stdout(const std::string& path) { return path.empty() || path == "-"; }

// ------------------------------------------------ checked writes

// A stream buffer on a file descriptor that remembers why a write failed
// (errno), so that the failure can be reported with its reason.
class FdBuf : public std::streambuf {
 public:
  explicit FdBuf(int fd) : fd_(fd), buf_(1 << 16) { reset(); }
  ~FdBuf() override { drain(); }
  FdBuf(const FdBuf&) = delete;
  FdBuf& operator=(const FdBuf&) = delete;
  int error() const { return error_; }
  bool drain() {
    const char* p = pbase();
    std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    while (n > 0 && error_ == 0) {
      const ssize_t w = ::write(fd_, p, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) {
        error_ = w < 0 ? errno : EIO;
        break;
      }
      p += w;
      n -= static_cast<std::size_t>(w);
    }
    reset();
    return error_ == 0;
  }
  void discard() { reset(); }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  void reset() { setp(buf_.data(), buf_.data() + buf_.size()); }
  int fd_;
  std::vector<char> buf_;
  int error_ = 0;
};

// Standard output is one channel for the whole process, whichever commands
// write to it.
struct StandardOutput {
  FdBuf buf{STDOUT_FILENO};
  std::ostream os{&buf};
};
StandardOutput& standard_output() {
  static StandardOutput out;
  return out;
}

}  // namespace

struct OutputFile::Impl {
  std::string name;
  bool to_stdout = false;
  int fd = -1;  // a file written in place (device, append)
  int append_slot = -1;
  Temp temp;
  fs::path target;
  std::unique_ptr<FdBuf> buf;
  std::unique_ptr<std::ostream> os;
  bool committed = false;

  FdBuf& buffer() { return to_stdout ? standard_output().buf : *buf; }
  std::ostream& stream() { return to_stdout ? standard_output().os : *os; }
  std::string what() const {
    return to_stdout ? std::string("standard output") : fmt::format("output file '{}'", name);
  }
  void attach(int d) {
    buf = std::make_unique<FdBuf>(d);
    os = std::make_unique<std::ostream>(buf.get());
  }
};

void check_output_path(const std::string& path) {
  if (is_stdout(path)) return;
  const Target t = resolve(path);
  switch (t.kind) {
    case Kind::Directory: refuse(path, "it is a directory");
    case Kind::Special:
      if (::access(t.path.c_str(), W_OK) != 0) refuse(path, std::strerror(errno));
      return;
    case Kind::Missing:
    case Kind::Regular: {
      Temp probe = create_temporary(t, path);
      remove_temporary(probe);
      return;
    }
  }
}

OutputFile::OutputFile(const std::string& path, Mode mode) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.name = is_stdout(path) ? std::string("standard output") : path;
  if (is_stdout(path)) {
    m.to_stdout = true;
    return;
  }
  const Target t = resolve(path);
  if (t.kind == Kind::Directory) refuse(path, "it is a directory");
  m.target = t.path;
  if (t.kind == Kind::Special || mode == Mode::Append) {
    const int flags = O_WRONLY | O_NOCTTY | O_CLOEXEC |
                      (mode == Mode::Append ? O_APPEND | O_CREAT : 0);
    m.fd = ::open(t.path.c_str(), flags, 0644);
    if (m.fd < 0) {
      if (errno == ENOENT)
        refuse(path, fmt::format("directory '{}' does not exist", directory_of(t.path).string()));
      refuse(path, std::strerror(errno));
    }
    m.attach(m.fd);
    if (mode == Mode::Append) m.append_slot = register_append(m.fd);
    return;
  }
  m.temp = create_temporary(t, path);
  m.attach(m.temp.fd);
}

OutputFile::~OutputFile() {
  Impl& m = *impl_;
  if (m.to_stdout) {
    // A failed run adds nothing more to standard output: what is still
    // buffered (often all of it) is dropped.
    if (m.committed) m.buffer().drain();
    else m.buffer().discard();
    return;
  }
  m.os.reset();
  m.buf.reset();  // writes out what is buffered
  release_append(m.append_slot);
  if (m.fd >= 0) ::close(m.fd);
  if (!m.committed) remove_temporary(m.temp);
}

std::ostream& OutputFile::stream() { return impl_->stream(); }

const std::string& OutputFile::name() const { return impl_->name; }

void OutputFile::flush() {
  Impl& m = *impl_;
  m.stream().flush();
  if (const int e = m.buffer().error())
    throw InputError(fmt::format("writing {} failed: {}", m.what(), std::strerror(e)));
  mark_append_complete(m.append_slot, m.fd);
}

void OutputFile::commit() {
  Impl& m = *impl_;
  flush();
  if (m.to_stdout) {
    m.committed = true;
    return;
  }
  const int fd = m.fd >= 0 ? m.fd : m.temp.fd;
  release_append(m.append_slot);
  m.append_slot = -1;
  m.fd = -1;
  m.temp.fd = -1;
  if (::close(fd) != 0)
    throw InputError(fmt::format("writing {} failed: {}", m.what(), std::strerror(errno)));
  if (!m.temp.path.empty()) {
    if (::rename(m.temp.path.c_str(), m.target.c_str()) != 0)
      throw InputError(fmt::format("cannot replace {}: {}", m.what(), std::strerror(errno)));
    release_temporary(m.temp.slot);
    m.temp = Temp{};
  }
  m.committed = true;
}

}  // namespace stsp
