#pragma once
// The commit of the build ("d65daed", "d65daed-dirty" with uncommitted
// changes, "unknown" outside git), written into every row of runs.tsv so a
// report names the code that made each run, not the code that drew it.

namespace mm::exp {

const char* build_commit();

}  // namespace mm::exp
