#pragma once
// Output files of every command. A file is written to a temporary file beside
// it and renamed onto it by commit(), so a failed or interrupted run never
// leaves a half-written file or replaces an existing one:
//  - the path is checked before any work (check_output_path, or opening the
//    OutputFile first): a missing or unwritable directory, or a directory as
//    the target, is one InputError line;
//  - a symbolic link is written through (its target is replaced, the link
//    stays), and so is a device node, FIFO or socket (/dev/null, /dev/full):
//    it is opened and written directly, never replaced by a regular file;
//  - every write is checked, standard output included: a failed one (a full
//    disk, /dev/full) is an InputError naming the output and the reason;
//  - SIGINT, SIGTERM, SIGHUP and SIGPIPE remove the temporary files of the
//    process before it dies of the signal, and temporary files left by a run
//    that was killed outright (SIGKILL, a power cut) are removed by the next
//    run on the same target. A temporary file is .NAME.tmp-XXXXXX; its writer
//    holds an flock on it, which is how a later run tells a stale one (no
//    lock) from one that another live run is still writing.
#include <iosfwd>
#include <memory>
#include <string>

namespace stsp {

// Throws InputError "cannot write output file '<path>': <reason>" unless
// `path` can be written; "" and "-" (standard output) always can. Removes the
// stale temporary files of the target. Commands call it for every output
// before they start computing.
void check_output_path(const std::string& path);

class OutputFile {
 public:
  enum class Mode {
    Replace,  // a temporary file renamed onto the target by commit()
    Append,   // written in place, at the end (created if missing): what was
              // written survives an interruption, for files that are resumed;
              // SIGINT, SIGTERM, SIGHUP and SIGPIPE cut the file back to the
              // end of its last flush(), so it holds only whole records
  };
  // "" or "-": standard output. Throws InputError as check_output_path does.
  explicit OutputFile(const std::string& path, Mode mode = Mode::Replace);
  // Without commit(): the temporary file is removed; on standard output,
  // what is not yet written out is dropped.
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  std::ostream& stream();
  // Writes out what is buffered; throws InputError naming the output and the
  // reason if this or any earlier write failed.
  void flush();
  // flush(), then the temporary file takes the target's place. Throws
  // InputError if anything could not be written; the target is then untouched.
  void commit();
  const std::string& name() const;  // the path, or "standard output"

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace stsp
