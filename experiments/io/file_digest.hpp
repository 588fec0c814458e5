#pragma once
// A file's size and content digest, as the journal records them for the maps
// it points to and for its entries themselves, so that `run --resume` can
// tell a complete map or entry from one cut short or edited since
// (docs/experiments.md, "Crash safety").
#include <string>

namespace mm::exp {

// "<bytes>:<FNV-1a 64-bit of the contents, 16 hex digits>"; throws
// std::runtime_error naming the file and the OS reason if it cannot be read.
std::string file_digest(const std::string& path);

// The same of a string held in memory (a journal entry's own text).
std::string text_digest(const std::string& text);

}  // namespace mm::exp
