#pragma once
// Whether a path the suite is about to read is a regular file it can open:
// a FIFO, a device or a directory would hang a read or fail with a message
// that names no cause (basic_filebuf::underflow, "bad file"), so every
// input (experiment files, manifests, .npy arrays) is checked first.
#include <cstdint>
#include <string>

namespace mm::exp {

// "" when path (after symlinks) is a regular file that this process can
// open for reading and at most max_bytes long; else why not: "no such
// file", "is a FIFO, not a regular file", "cannot be read: Permission
// denied", "is 52.4 MB, more than …".
std::string input_file_problem(const std::string& path, std::uintmax_t max_bytes = UINTMAX_MAX);

// The whole text of a small input file, checked as above on the descriptor it
// is read from, so a file swapped or made unreadable after a check cannot
// reach a parser as "bad file": on failure returns "" and sets why (else
// clears it), with the OS's reason for a failed read.
std::string read_input_file(const std::string& path, std::uintmax_t max_bytes, std::string& why);

}  // namespace mm::exp
