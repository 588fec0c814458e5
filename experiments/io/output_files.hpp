#pragma once
// The file steps every output of `mapmaker` is written with: each one is a
// fault point (fault_injection.hpp) and fails with an OutputError that names
// the path and the OS reason (strerror), never leaving its temporary behind.
// A file is written to PATH.tmp.PID and renamed over PATH, so a reader (or a
// kill) sees the previous file or the new one, never a part of it.
#include <stdexcept>
#include <string>

namespace mm::exp {

// Writing an output failed (a full disk, no permission, …): the path and the
// OS reason. It is not a run's outcome: it stops the command (exit status 1).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws OutputError "PATH: cannot WHAT: REASON" (REASON: strerror(err)).
[[noreturn]] void fail_output(const std::string& what, const std::string& path, int err);

// PATH.tmp.PID: this process's temporary beside path.
std::string temporary_path(const std::string& path);

// Writes contents to path through temporary_path(path) + rename.
void write_file_atomically(const std::string& path, const std::string& contents);

// Copies the file from → to through a temporary + rename.
void copy_file_atomically(const std::string& from, const std::string& to);

// rename(2) of from over to.
void rename_output(const std::string& from, const std::string& to);

// Removes a file or a whole folder; nothing if it is absent.
void remove_output(const std::string& path);

// Removes the temporaries (NAME.tmp.DIGITS) left directly in dir by a killed
// writer; returns how many. Call it holding dir's FolderLock: no live writer
// has a temporary there then.
int remove_stale_temporaries(const std::string& dir);

}  // namespace mm::exp
