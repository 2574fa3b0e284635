// Output paths that never destroy what the program did not make: files are replaced atomically,
// devices and pipes are written in place, a report folder replaces only an earlier report, and an
// interrupted or failed run leaves nothing behind. Every command that writes uses this module.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "motobalance/core/error.hpp"

namespace motobalance::io {

/// An output that cannot be written: a refused path (a folder where a file is wanted, a folder that
/// is not an earlier report, a block device...), a filesystem error, a full disk. The message names
/// the option (or "standard output"), the path and the reason. Bad input: exit status 2.
class OutputError : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
};

/// SIGINT or SIGTERM arrived while outputs were being written (inside an InterruptScope); what was
/// begun has been removed by the time this reaches the caller.
class Interrupted : public Error {
 public:
  explicit Interrupted(int signal);
  int signal() const { return signal_; }

 private:
  int signal_;
};

/// An output complete but not yet put in place: a staged file or folder. `finish` puts a
/// command's outputs in place in the order that keeps "exit status 2: nothing written" true.
class Pending {
 public:
  virtual ~Pending() = default;
  /// Puts the output in place. Throws OutputError or Interrupted.
  virtual void commit() = 0;
  /// True for an output that is a stream (a character device, a FIFO), written in place by
  /// `commit`: what reached it cannot be taken back. False for a file or a folder, renamed into
  /// place by `commit`.
  virtual bool stream() const = 0;

 protected:
  Pending() = default;
  Pending(const Pending&) = default;
  Pending& operator=(const Pending&) = default;
};

/// A file written whole: either a temporary file renamed into place (`commit`) or, for a device or
/// pipe, the text kept until `commit` writes it in place. Destroying it uncommitted removes the
/// temporary file. Move-only.
class PendingFile : public Pending {
 public:
  PendingFile(PendingFile&& other) noexcept;
  PendingFile& operator=(PendingFile&&) = delete;
  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;
  ~PendingFile() override;
  /// Puts the file in place (rename, or the in-place write). Throws OutputError or Interrupted.
  void commit() override;
  bool stream() const override { return temp_.empty(); }

 private:
  friend class OutputFile;
  PendingFile(std::string option, std::filesystem::path target, std::filesystem::path temp, std::string text);
  std::string option_;
  std::filesystem::path target_, temp_;  // temp_ empty: written in place at commit
  std::string text_;
  bool done_ = false;
};

/// A file named by the user (`option` is how, e.g. "--json"). What stands at the path, looked at
/// when this is constructed (before any work is done) and again when it is written, decides how:
/// - nothing, or a regular file: the text goes into a temporary file beside it, unique to the
///   process (`.NAME.PID-RANDOM.tmp`, NAME shortened when the whole would pass the folder's limit
///   on names, so that any legal name works), which is renamed over the path when complete; an
///   existing file's permissions are kept;
/// - a symbolic link (or a chain of them): followed; what it points to is written as above and
///   the link itself is kept;
/// - a character device or a FIFO (/dev/null, /dev/stdout, a named pipe): written in place, never
///   removed or replaced;
/// - an empty path, a folder, a block device, a socket, or a path whose folder does not exist:
///   refused with OutputError.
class OutputFile {
 public:
  OutputFile(std::string option, const std::filesystem::path& path);
  /// The path as the user named it.
  const std::filesystem::path& path() const { return path_; }
  /// Where the text goes: absolute, with every symbolic link followed.
  const std::filesystem::path& target() const { return target_; }
  const std::string& option() const { return option_; }
  /// Writes `text` to the temporary file (or keeps it, for a device or pipe); `commit` puts it in place.
  PendingFile stage(std::string_view text) const;
  /// `stage(text).commit()`.
  void write(std::string_view text) const;

 private:
  std::string option_;
  std::filesystem::path path_, target_;
};

/// The marker file that an OutputFolder writes into every folder it makes: its first line names
/// the program, the other lines list the files of the folder (relative paths).
inline constexpr std::string_view kFolderMarker = ".motobalance-output";

/// A folder of outputs (`--out`), written whole into a hidden temporary sibling
/// (`.NAME.tmp-PID-RANDOM`, NAME shortened as for OutputFile) and swapped into place only when
/// complete. Accepted (checked when constructed, and again at the swap): a path that does not exist
/// in an existing folder, an empty folder, or an earlier output folder: one holding the marker file
/// and nothing the marker does not list (an output folder inside it vouched for by its own marker).
/// Refused with OutputError: an empty path, anything that is not a folder, any other non-empty
/// folder (nothing in it is touched; a report written before the marker existed is one of them,
/// whatever it holds: the message says to remove it or choose another folder), the working
/// directory or one of its ancestors. A symbolic link to a folder is followed.
class OutputFolder {
 public:
  OutputFolder(std::string option, const std::filesystem::path& path);
  const std::filesystem::path& path() const { return path_; }
  /// Absolute, links followed.
  const std::filesystem::path& target() const { return target_; }
  const std::string& option() const { return option_; }

  /// The temporary folder being filled. Destroying it uncommitted removes it and all it holds.
  class Staging : public Pending {
   public:
    Staging(Staging&& other) noexcept;
    Staging& operator=(Staging&&) = delete;
    Staging(const Staging&) = delete;
    Staging& operator=(const Staging&) = delete;
    ~Staging() override;
    /// The folder to write into.
    const std::filesystem::path& dir() const { return dir_; }
    /// Writes `text` to `relative` inside dir() (a failed write throws OutputError).
    void write(const std::filesystem::path& relative, std::string_view text) const;
    /// Writes the marker and swaps the folder into place (an earlier output folder is moved aside
    /// first and removed last; it is put back if the swap fails). Throws OutputError or Interrupted.
    void commit() override;
    bool stream() const override { return false; }

   private:
    friend class OutputFolder;
    Staging(const OutputFolder& folder, std::filesystem::path dir);
    std::string option_;
    std::filesystem::path path_, target_, dir_;
    bool done_ = false;
  };
  /// Creates the temporary folder.
  Staging stage() const;

 private:
  std::string option_;
  std::filesystem::path path_, target_;
};

/// Throws OutputError when `file` would be written into (or over) `folder`, which is replaced whole.
void check_apart(const OutputFolder& folder, const OutputFile& file);

/// Throws OutputError when writing `file` would replace `input`, a file the command reads (named by
/// `input_option`, e.g. "--robot"): the same file by identity (device and inode), so a symbolic or
/// a hard link to the input is refused too. The message names both options and paths. An empty
/// `input` (a built-in default) or one that does not exist never collides.
void check_not_input(const OutputFile& file, const std::string& input_option,
                     const std::filesystem::path& input);

/// Throws OutputError when replacing `folder` would remove `input`: the input lies in it (its path
/// with links followed), or a file in it is the input (a hard link).
void check_not_input(const OutputFolder& folder, const std::string& input_option,
                     const std::filesystem::path& input);

/// Flushes the standard output; throws OutputError naming "standard output" and the reason when
/// anything written to it was lost (a full disk, a closed pipe with SIGPIPE ignored, /dev/full).
void flush_stdout();

/// Puts a command's results out once everything is rendered and staged, in an order that keeps
/// "exit status 2: nothing written" true for files: first the `outputs` that are streams (devices,
/// pipes; what reaches them cannot be taken back), then `text` on the standard output, flushed (a
/// full or closed standard output stops here, before any file is in place), and last the files and
/// folders, renamed into place in the order given. Throws OutputError or Interrupted; the outputs
/// not yet committed are then removed by their destructors.
void finish(std::string_view text, const std::vector<Pending*>& outputs);

/// While one exists, SIGINT and SIGTERM do not kill the process at once: they are recorded,
/// blocking calls return early, and `check_interrupted()` (called by every write of this module
/// and by `run_program`) throws Interrupted, so the writer removes what it began. Outside such a
/// scope both signals keep their default action. When the scope ends with a signal still pending
/// (everything was already committed), the signal's default action is taken then.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
};

/// Throws Interrupted when SIGINT or SIGTERM arrived inside an InterruptScope.
void check_interrupted();

/// Ends the process by `signal` with its default action, as if it had not been caught (so a shell
/// sees the usual status, 128 + signal, and stops a loop on Ctrl-C).
[[noreturn]] void die_of(int signal);

/// Result of a program run by run_program.
struct ProgramRun {
  int exit_status = -1;  ///< the exit status, or -1 when the program was killed by a signal
  int signal = 0;        ///< the signal that killed it, or 0
};

/// Runs `argv` (argv[0] looked up on PATH) in the folder `dir` (the current one when empty) with
/// stdin from /dev/null, stdout to /dev/null and stderr into the file `log` (an absolute path, or
/// relative to the current folder), and waits for it. Throws OutputError when it cannot be started
/// (naming the program and the reason) and Interrupted when SIGINT or SIGTERM arrives meanwhile
/// (the program is then stopped too).
ProgramRun run_program(const std::vector<std::string>& argv, const std::filesystem::path& log,
                       const std::filesystem::path& dir = {});

}  // namespace motobalance::io
