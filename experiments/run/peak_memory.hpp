#pragma once
// Peak resident memory of this process, per run: the kernel's high-water mark
// (VmHWM), reset before each run so that a sweep's rows do not inherit the
// largest run before them.
namespace mm::exp {

// Resets the high-water mark to the current resident size (Linux 4.0+,
// /proc/self/clear_refs); false where the kernel does not offer it.
bool reset_peak_rss();
// The high-water mark in bytes since the last reset (or the process start); 0 if unknown.
double peak_rss_bytes();
// Resident file-backed pages in bytes (RssFile): the binary, its shared
// libraries and Open MPI's components, which processes on one node share; 0 if unknown.
double file_rss_bytes();

}  // namespace mm::exp
