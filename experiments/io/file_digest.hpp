#pragma once
// A file's size and content digest, as the journal records them for the maps
// it points to, so that `run --resume` can tell a complete map from one cut
// short or rewritten since (docs/experiments.md, "Crash safety").
#include <string>

namespace mm::exp {

// "<bytes>:<FNV-1a 64-bit of the contents, 16 hex digits>"; throws
// std::runtime_error naming the file and the OS reason if it cannot be read.
std::string file_digest(const std::string& path);

}  // namespace mm::exp
