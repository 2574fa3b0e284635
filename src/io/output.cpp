// Output paths that never destroy what the program did not make (see output.hpp for the rules).
#include "motobalance/io/output.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <random>
#include <set>
#include <sstream>

extern char** environ;

namespace motobalance::io {

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// Signals: recorded inside a scope, default action outside.

volatile std::sig_atomic_t g_signal = 0;
int g_depth = 0;
struct sigaction g_old_int, g_old_term;

extern "C" void record_signal(int s) { g_signal = s; }

void install(int s, struct sigaction* old) {
  sigaction(s, nullptr, old);
  if (old->sa_handler == SIG_IGN) return;  // a background job ignores SIGINT: keep it so
  struct sigaction sa {};
  sa.sa_handler = record_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: blocking calls return EINTR so that the writer can stop
  sigaction(s, &sa, nullptr);
}

void enter_scope() {
  if (g_depth++ == 0) {
    g_signal = 0;
    install(SIGINT, &g_old_int);
    install(SIGTERM, &g_old_term);
  }
}

void leave_scope() {
  if (--g_depth > 0) return;
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
  // A signal that came after the last check, when everything was already in place: act on it
  // now. While an exception unwinds (Interrupted among them), the caller decides.
  if (g_signal != 0 && std::uncaught_exceptions() == 0) die_of(g_signal);
  g_signal = 0;
}

std::string signal_name(int s) {
  if (s == SIGINT) return "SIGINT";
  if (s == SIGTERM) return "SIGTERM";
  return fmt::format("signal {}", s);
}

std::string reason(int err) { return std::strerror(err); }

// ---------------------------------------------------------------------------------------------
// Files.

std::string random_tag() {
  static std::mt19937 gen(std::random_device{}());
  return fmt::format("{}-{:08x}", ::getpid(), static_cast<unsigned>(gen()));
}

// `name` cut to at most `room` bytes, never inside a UTF-8 sequence.
std::string cut_name(std::string name, size_t room) {
  if (name.size() <= room) return name;
  name.resize(room);
  // Walk back from the end to the lead byte of the last character; drop it when its sequence
  // was cut short.
  size_t lead = name.size();
  while (lead > 0 && (static_cast<unsigned char>(name[lead - 1]) & 0xC0) == 0x80) --lead;
  if (lead == 0) return name;
  const auto c = static_cast<unsigned char>(name[lead - 1]);
  const size_t want = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 1;
  if (name.size() - (lead - 1) < want) name.resize(lead - 1);
  return name;
}

// A hidden sibling of `target` for a temporary or an old copy, ".NAME<suffix>": the target's name
// is shortened so that the whole stays within the folder's limit on names (NAME_MAX, 255 bytes on
// the usual file systems), so that every name the user may give can be written.
fs::path sibling(const fs::path& target, const std::string& suffix) {
  long max = ::pathconf(target.parent_path().c_str(), _PC_NAME_MAX);
  if (max <= 0) max = 255;
  const size_t limit = static_cast<size_t>(max);
  const size_t room = limit > suffix.size() + 2 ? limit - suffix.size() - 1 : 1;
  std::string name(1, '.');  // appended, not `"." + a + b`: GCC 12 warns falsely (-Wrestrict) on that
  name.append(cut_name(target.filename().string(), room));
  name.append(suffix);
  return target.parent_path() / name;
}

// Writes all of `text` to `fd`; returns 0 or the errno of the failure. A signal inside a scope
// ends the write (EINTR) with Interrupted.
int write_all(int fd, std::string_view text) {
  const char* p = text.data();
  size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) {
        if (g_signal != 0) return EINTR;
        continue;
      }
      return errno;
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  return 0;
}

// lstat, with the errno on failure (0 when it exists).
int lstat_of(const fs::path& p, struct stat* st) { return ::lstat(p.c_str(), st) == 0 ? 0 : errno; }
int stat_of(const fs::path& p, struct stat* st) { return ::stat(p.c_str(), st) == 0 ? 0 : errno; }

// "NAME: what" where NAME is the option and the path as the user wrote them.
std::string where(const std::string& option, const fs::path& path) {
  return fmt::format("{} {}", option, path.string());
}

// The absolute path with the links of its folder resolved, then the final component followed
// through any chain of symbolic links (a dangling link gives the path it points to).
fs::path follow_links(const std::string& option, const fs::path& path) {
  const fs::path a = fs::absolute(path);
  std::error_code ec;
  fs::path t = fs::weakly_canonical(a.parent_path(), ec);
  if (ec) t = a.parent_path();
  t /= a.filename();
  for (int hops = 0;; ++hops) {
    struct stat st {};
    if (lstat_of(t, &st) != 0 || !S_ISLNK(st.st_mode)) return t;
    if (hops == 40)
      throw OutputError(fmt::format("{}: too many levels of symbolic links", where(option, path)));
    const fs::path link = fs::read_symlink(t, ec);
    if (ec)
      throw OutputError(fmt::format("{}: cannot read the link ({})", where(option, path), ec.message()));
    const fs::path next = link.is_absolute() ? link : t.parent_path() / link;
    // The links of /proc (/dev/stdout -> /proc/self/fd/1 -> "pipe:[1234]") name no path, but the
    // kernel follows them: the link itself is then the way to the pipe or socket.
    struct stat followed {};
    if (lstat_of(next, &st) == ENOENT && stat_of(t, &followed) == 0) return t;
    fs::path parent = fs::weakly_canonical(next.parent_path(), ec);
    if (ec) parent = next.parent_path();
    t = parent / next.filename();
  }
}

// What the file rules say of `t`: writable by rename, in place, or refused (throws).
enum class FileKind { kMissing, kRegular, kInPlace };

// Throws when no file can be made in the folder `dir` (the temporary file, the staging folder):
// said before any work, not after it.
void check_writable_folder(const std::string& option, const fs::path& shown, const fs::path& dir) {
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    throw OutputError(fmt::format("{}: cannot write in the folder {} ({})", where(option, shown),
                                  dir.string(), reason(errno)));
  }
}

FileKind classify_file(const std::string& option, const fs::path& shown, const fs::path& t) {
  struct stat st {};
  const int err = stat_of(t, &st);
  if (err == ENOENT) {
    struct stat pst {};
    if (stat_of(t.parent_path(), &pst) != 0 || !S_ISDIR(pst.st_mode)) {
      throw OutputError(
          fmt::format("{}: the folder {} does not exist", where(option, shown), t.parent_path().string()));
    }
    check_writable_folder(option, shown, t.parent_path());
    return FileKind::kMissing;
  }
  if (err != 0) throw OutputError(fmt::format("{}: cannot write ({})", where(option, shown), reason(err)));
  if (S_ISREG(st.st_mode)) {
    check_writable_folder(option, shown, t.parent_path());
    return FileKind::kRegular;
  }
  if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) return FileKind::kInPlace;
  if (S_ISDIR(st.st_mode))
    throw OutputError(fmt::format("{}: is a folder, not a file", where(option, shown)));
  if (S_ISBLK(st.st_mode))
    throw OutputError(fmt::format("{}: is a block device; refusing to write to it", where(option, shown)));
  throw OutputError(fmt::format(
      "{}: is neither a file, a character device nor a FIFO; refusing to write to it", where(option, shown)));
}

// Creates `p` (which must not exist) with `text`; returns 0 or the errno of the failure, and
// leaves nothing behind on failure.
int create_with(const fs::path& p, std::string_view text, int flags, mode_t mode) {
  const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | flags, mode);
  if (fd < 0) return errno;
  int err = write_all(fd, text);
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) ::unlink(p.c_str());
  return err;
}

// The relative paths of every non-folder entry under `dir`, sorted (links are not followed).
std::vector<std::string> files_under(const fs::path& dir) {
  std::vector<std::string> out;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator(); ++it) {
    if (it->symlink_status().type() != fs::file_type::directory)
      out.push_back(it->path().lexically_relative(dir).generic_string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

constexpr std::string_view kMarkerHeader =
    "motobalance output folder: replaced whole by the next run that writes it";

// Why `dir` (an existing folder) may not be replaced, or "" when it may: it is empty, or an
// earlier output folder (its marker lists everything in it).
std::string not_replaceable(const fs::path& dir) {
  std::error_code ec;
  if (fs::is_empty(dir, ec)) return "";
  if (ec) return fmt::format("cannot read it ({})", ec.message());
  std::vector<std::string> present;
  try {
    present = files_under(dir);
  } catch (const fs::filesystem_error& e) {
    return fmt::format("cannot read it ({})", e.code().message());
  }
  const fs::path marker = dir / kFolderMarker;
  if (fs::is_regular_file(marker, ec)) {
    std::ifstream in(marker);
    std::string line;
    std::getline(in, line);
    if (line != kMarkerHeader)
      return fmt::format("its {} file was not written by motobalance", kFolderMarker);
    std::set<std::string> listed{std::string(kFolderMarker)};
    while (std::getline(in, line)) listed.insert(line);
    // An output folder written into this one (the verdict's chapter in a report, real-robot/):
    // its own marker vouches for what it holds.
    for (const auto& f : present) {
      const fs::path p(f);
      if (p.filename() != kFolderMarker || p.parent_path().empty()) continue;
      std::ifstream nested(dir / p);
      std::string head;
      std::getline(nested, head);
      if (head != kMarkerHeader) continue;
      const std::string prefix = p.parent_path().generic_string() + "/";
      listed.insert(f);
      while (std::getline(nested, line)) listed.insert(prefix + line);
    }
    for (const auto& f : present) {
      if (!listed.count(f))
        return fmt::format("it holds {}, which motobalance did not write there; nothing was touched", f);
    }
    return "";
  }
  // No marker: whatever it holds, motobalance did not write it, or wrote it before the marker
  // existed; the names of the files prove nothing, so it is never replaced.
  return fmt::format(
      "it is not empty and has no {} marker, so it is not a folder that motobalance wrote (a report "
      "made before the marker existed is one of them); nothing was touched: remove it yourself or "
      "choose another folder",
      kFolderMarker);
}

// Is `inner` equal to `outer` or below it (component-wise, both absolute and normalized)?
bool within(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

fs::path canonical_dir(const fs::path& path) {
  std::error_code ec;
  fs::path t = fs::weakly_canonical(fs::absolute(path), ec);
  if (ec) t = fs::absolute(path).lexically_normal();
  if (!t.has_filename() && t.has_relative_path()) t = t.parent_path();
  return t;
}

}  // namespace

Interrupted::Interrupted(int signal)
    : Error(fmt::format("interrupted by {}; nothing was written", signal_name(signal))), signal_(signal) {}

// ---------------------------------------------------------------------------------------------

PendingFile::PendingFile(std::string option, fs::path target, fs::path temp, std::string text)
    : option_(std::move(option)), target_(std::move(target)), temp_(std::move(temp)), text_(std::move(text)) {
  enter_scope();
}

PendingFile::PendingFile(PendingFile&& other) noexcept
    : option_(std::move(other.option_)),
      target_(std::move(other.target_)),
      temp_(std::move(other.temp_)),
      text_(std::move(other.text_)),
      done_(other.done_) {
  other.done_ = true;
  other.temp_.clear();
  enter_scope();  // `other` leaves its own when destroyed
}

PendingFile::~PendingFile() {
  if (!done_ && !temp_.empty()) ::unlink(temp_.c_str());
  leave_scope();
}

void PendingFile::commit() {
  if (done_) return;
  check_interrupted();
  if (temp_.empty()) {
    const int fd = ::open(target_.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) {
      if (errno == EINTR) check_interrupted();
      throw OutputError(fmt::format("{} {}: cannot open ({})", option_, target_.string(), reason(errno)));
    }
    int err = write_all(fd, text_);
    if (::close(fd) != 0 && err == 0) err = errno;
    check_interrupted();
    if (err != 0)
      throw OutputError(fmt::format("{} {}: cannot write ({})", option_, target_.string(), reason(err)));
  } else if (::rename(temp_.c_str(), target_.c_str()) != 0) {
    const int err = errno;
    throw OutputError(
        fmt::format("{} {}: cannot put the file in place ({})", option_, target_.string(), reason(err)));
  }
  done_ = true;
}

OutputFile::OutputFile(std::string option, const fs::path& path) : option_(std::move(option)), path_(path) {
  if (path.empty()) throw OutputError(fmt::format("{}: the path is empty", option_));
  const fs::path name = fs::absolute(path).filename();
  if (name.empty() || name == "." || name == "..")
    throw OutputError(fmt::format("{}: names a folder, not a file", where(option_, path_)));
  target_ = follow_links(option_, path_);
  classify_file(option_, path_, target_);
}

PendingFile OutputFile::stage(std::string_view text) const {
  enter_scope();
  struct Leave {
    ~Leave() { leave_scope(); }
  } leave;
  check_interrupted();
  const FileKind kind = classify_file(option_, path_, target_);
  if (kind == FileKind::kInPlace) return PendingFile(option_, target_, {}, std::string(text));
  mode_t mode = 0666;
  struct stat st {};
  const bool keep_mode = kind == FileKind::kRegular && stat_of(target_, &st) == 0;
  for (int attempt = 0; attempt < 100; ++attempt) {
    const fs::path temp = sibling(target_, fmt::format(".{}.tmp", random_tag()));
    const int err = create_with(temp, text, O_EXCL, mode);
    if (err == EEXIST) continue;
    check_interrupted();
    if (err != 0) throw OutputError(fmt::format("{}: cannot write ({})", where(option_, path_), reason(err)));
    PendingFile pending(option_, target_, temp, "");
    if (keep_mode) ::chmod(temp.c_str(), st.st_mode & 07777);
    return pending;
  }
  throw OutputError(fmt::format("{}: cannot create a temporary file beside it", where(option_, path_)));
}

void OutputFile::write(std::string_view text) const { stage(text).commit(); }

// ---------------------------------------------------------------------------------------------

OutputFolder::OutputFolder(std::string option, const fs::path& path)
    : option_(std::move(option)), path_(path) {
  if (path.empty()) throw OutputError(fmt::format("{}: the path is empty", option_));
  target_ = canonical_dir(path);
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  if (!ec && within(cwd, target_)) {
    throw OutputError(
        fmt::format("{}: is the working folder or one of its ancestors; choose a folder of its own",
                    where(option_, path_)));
  }
  struct stat st {};
  const int err = lstat_of(target_, &st);
  if (err == ENOENT) {
    struct stat pst {};
    if (stat_of(target_.parent_path(), &pst) != 0 || !S_ISDIR(pst.st_mode)) {
      throw OutputError(fmt::format("{}: the folder {} does not exist", where(option_, path_),
                                    target_.parent_path().string()));
    }
    check_writable_folder(option_, path_, target_.parent_path());
    return;
  }
  if (err != 0) throw OutputError(fmt::format("{}: cannot use it ({})", where(option_, path_), reason(err)));
  if (S_ISLNK(st.st_mode)) throw OutputError(fmt::format("{}: is a link to nothing", where(option_, path_)));
  if (!S_ISDIR(st.st_mode))
    throw OutputError(
        fmt::format("{}: exists and is not a folder; nothing was written", where(option_, path_)));
  if (const std::string why = not_replaceable(target_); !why.empty())
    throw OutputError(fmt::format("{}: {}", where(option_, path_), why));
  check_writable_folder(option_, path_, target_.parent_path());
}

OutputFolder::Staging OutputFolder::stage() const {
  check_interrupted();
  for (int attempt = 0; attempt < 100; ++attempt) {
    const fs::path dir = sibling(target_, ".tmp-" + random_tag());
    if (::mkdir(dir.c_str(), 0777) == 0) return Staging(*this, dir);
    if (errno != EEXIST) {
      throw OutputError(fmt::format("{}: cannot create a temporary folder beside it ({})",
                                    where(option_, path_), reason(errno)));
    }
  }
  throw OutputError(fmt::format("{}: cannot create a temporary folder beside it", where(option_, path_)));
}

OutputFolder::Staging::Staging(const OutputFolder& folder, fs::path dir)
    : option_(folder.option_), path_(folder.path_), target_(folder.target_), dir_(std::move(dir)) {
  enter_scope();
}

OutputFolder::Staging::Staging(Staging&& other) noexcept
    : option_(std::move(other.option_)),
      path_(std::move(other.path_)),
      target_(std::move(other.target_)),
      dir_(std::move(other.dir_)),
      done_(other.done_) {
  other.done_ = true;
  other.dir_.clear();
  enter_scope();
}

OutputFolder::Staging::~Staging() {
  if (!done_ && !dir_.empty()) {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  leave_scope();
}

void OutputFolder::Staging::write(const fs::path& relative, std::string_view text) const {
  check_interrupted();
  const fs::path p = dir_ / relative;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  const int err = create_with(p, text, O_TRUNC, 0666);
  check_interrupted();
  if (err != 0 || ec) {
    throw OutputError(fmt::format("{}: cannot write {} ({})", where(option_, path_), relative.string(),
                                  err != 0 ? reason(err) : ec.message()));
  }
}

void OutputFolder::Staging::commit() {
  if (done_) return;
  check_interrupted();
  const auto fail = [&](const std::string& what) {
    return OutputError(fmt::format("{}: {}", where(option_, path_), what));
  };
  std::string marker = std::string(kMarkerHeader) + "\n";
  for (const auto& f : files_under(dir_)) marker += f + "\n";
  write(fs::path(kFolderMarker), marker);

  const fs::path& target = target_;
  struct stat st {};
  const int err = lstat_of(target, &st);
  fs::path old;
  if (err == 0) {
    if (!S_ISDIR(st.st_mode)) throw fail("appeared meanwhile and is not a folder; nothing was written");
    if (const std::string why = not_replaceable(target); !why.empty()) throw fail(why);
    std::error_code ec;
    if (!fs::is_empty(target, ec)) {
      old = sibling(target, ".old-" + random_tag());
      if (::rename(target.c_str(), old.c_str()) != 0)
        throw fail(fmt::format("cannot move the earlier folder aside ({})", reason(errno)));
    }
  } else if (err != ENOENT) {
    throw fail(fmt::format("cannot use it ({})", reason(err)));
  }
  if (::rename(dir_.c_str(), target.c_str()) != 0) {
    const int e = errno;
    if (!old.empty()) ::rename(old.c_str(), target.c_str());
    throw fail(fmt::format("cannot put the folder in place ({})", reason(e)));
  }
  done_ = true;
  if (!old.empty()) {
    std::error_code ec;
    fs::remove_all(old, ec);
  }
}

void check_apart(const OutputFolder& folder, const OutputFile& file) {
  if (within(file.target(), folder.target())) {
    throw OutputError(fmt::format("{}: lies in {} {}, which is replaced whole; write it elsewhere",
                                  where(file.option(), file.path()), folder.option(),
                                  folder.path().string()));
  }
}

namespace {

// The identity of the file at `p` (links followed), or false when there is none.
bool identity(const fs::path& p, struct stat* st) { return stat_of(p, st) == 0; }

bool same_file(const struct stat& a, const struct stat& b) {
  return a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

}  // namespace

void check_not_input(const OutputFile& file, const std::string& input_option, const fs::path& input) {
  struct stat in {
  }, out{};
  if (input.empty() || !identity(input, &in) || !identity(file.target(), &out) || !same_file(in, out)) return;
  throw OutputError(
      fmt::format("{}: is the input {} {}; writing it would replace what the command reads: "
                  "write it elsewhere",
                  where(file.option(), file.path()), input_option, input.string()));
}

void check_not_input(const OutputFolder& folder, const std::string& input_option, const fs::path& input) {
  struct stat in {};
  if (input.empty() || !identity(input, &in)) return;
  const auto refuse = [&] {
    return OutputError(
        fmt::format("{}: holds the input {} {}, which replacing the folder would remove: "
                    "choose another folder",
                    where(folder.option(), folder.path()), input_option, input.string()));
  };
  std::error_code ec;
  const fs::path real = fs::weakly_canonical(fs::absolute(input), ec);
  if (!ec && within(real, folder.target())) throw refuse();
  // A hard link to the input inside the folder: same identity under another name.
  struct stat st {};
  if (lstat_of(folder.target(), &st) != 0 || !S_ISDIR(st.st_mode)) return;
  for (auto it = fs::recursive_directory_iterator(folder.target(), ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    struct stat f {};
    if (lstat_of(it->path(), &f) == 0 && S_ISREG(f.st_mode) && same_file(f, in)) throw refuse();
  }
}

void flush_stdout() {
  errno = 0;
  std::cout.flush();
  const bool lost = std::fflush(stdout) != 0 || std::ferror(stdout) != 0 || !std::cout;
  if (lost) {
    const int err = errno;
    std::clearerr(stdout);
    std::cout.clear();
    throw OutputError(
        fmt::format("standard output: cannot write ({})", err != 0 ? reason(err) : "write error"));
  }
}

void finish(std::string_view text, const std::vector<Pending*>& outputs) {
  // While files are staged, a closed pipe (the standard output, a FIFO) must not kill the process
  // before they are removed: SIGPIPE is ignored meanwhile, so the write fails with EPIPE and the
  // staged files go with the exception. Without staged files the signal keeps its usual effect.
  const bool staged =
      std::any_of(outputs.begin(), outputs.end(), [](const Pending* p) { return !p->stream(); });
  struct sigaction old_pipe {};
  if (staged) {
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    sigaction(SIGPIPE, &ignore, &old_pipe);
  }
  struct Restore {
    bool on;
    const struct sigaction* old;
    ~Restore() {
      if (on) sigaction(SIGPIPE, old, nullptr);
    }
  } restore{staged, &old_pipe};
  for (Pending* p : outputs)
    if (p->stream()) p->commit();
  std::cout << text;
  flush_stdout();
  for (Pending* p : outputs)
    if (!p->stream()) p->commit();
}

InterruptScope::InterruptScope() { enter_scope(); }
InterruptScope::~InterruptScope() { leave_scope(); }

void check_interrupted() {
  if (g_signal != 0) throw Interrupted(g_signal);
}

void die_of(int signal) {
  std::fflush(stderr);
  ::signal(signal, SIG_DFL);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, signal);
  sigprocmask(SIG_UNBLOCK, &set, nullptr);
  ::raise(signal);
  ::_exit(128 + signal);
}

ProgramRun run_program(const std::vector<std::string>& argv, const fs::path& log, const fs::path& dir) {
  check_interrupted();
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
  // After the log is opened, so that a relative log path means the same file as for the caller.
  if (!dir.empty()) posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw OutputError(fmt::format("cannot run {} ({})", argv.front(), reason(rc)));
  int status = 0;
  for (;;) {
    if (::waitpid(pid, &status, 0) == pid) break;
    if (errno != EINTR)
      throw OutputError(fmt::format("cannot wait for {} ({})", argv.front(), reason(errno)));
    if (g_signal != 0) {
      ::kill(pid, SIGTERM);
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      throw Interrupted(g_signal);
    }
  }
  check_interrupted();  // a Ctrl-C reaches the whole process group: the program may have died of it
  ProgramRun run;
  if (WIFEXITED(status)) run.exit_status = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) run.signal = WTERMSIG(status);
  return run;
}

}  // namespace motobalance::io
