#include "experiments/io/output_staging.hpp"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <vector>

#include "experiments/io/fault_injection.hpp"
#include "experiments/io/output_files.hpp"

namespace mm::exp {

namespace fs = std::filesystem;

namespace {

// Whether name is prefix followed by digits only (a process id).
bool is_named_by_a_process(const std::string& name, const std::string& prefix) {
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return false;
  for (std::size_t i = prefix.size(); i < name.size(); ++i)
    if (name[i] < '0' || name[i] > '9') return false;
  return true;
}

std::string sibling_prefix(const fs::path& dir) { return "." + dir.filename().string() + ".staging."; }
const char* const kInsidePrefix = ".staging.";

// Whether path is dir or lies inside it (both canonical).
bool is_within(const fs::path& path, const fs::path& dir) {
  auto p = path.begin();
  for (auto d = dir.begin(); d != dir.end(); ++d, ++p)
    if (p == path.end() || *p != *d) return false;
  return true;
}

// Removes what a killed or failed writer left; a failure only warns: the
// leftover is ignored by readers, and the next writer tries again.
void remove_leftover(const std::string& path) {
  try {
    remove_output(path);
  } catch (const OutputError& e) {
    spdlog::warn("{} (left for the next writer to remove)", e.what());
  }
}

// A file: hard-linked (copied where the file system has no hard links); a
// folder: recreated and its entries linked; a symbolic link: copied.
void link_tree(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  const auto status = fs::symlink_status(from, ec);
  if (ec) fail_output("read", from.string(), ec.value());
  if (fs::is_symlink(status)) {
    if (const int injected = fault_point("link", to.string()); injected != 0) fail_output("link", to.string(), injected);
    fs::copy_symlink(from, to, ec);
    if (ec) fail_output("link", to.string(), ec.value());
  } else if (fs::is_directory(status)) {
    if (const int injected = fault_point("mkdir", to.string()); injected != 0 || ::mkdir(to.c_str(), 0755) != 0)
      fail_output("create the folder", to.string(), injected != 0 ? injected : errno);
    for (fs::directory_iterator it(from, ec), end; !ec && it != end; it.increment(ec))
      link_tree(it->path(), to / it->path().filename());
    if (ec) fail_output("read the folder", from.string(), ec.value());
  } else {
    int err = fault_point("link", to.string());
    if (err == 0 && ::link(from.c_str(), to.c_str()) != 0) err = errno;
    if (err == EXDEV || err == EPERM || err == EMLINK || err == ENOTSUP) {
      fs::copy_file(from, to, ec);
      err = ec ? ec.value() : 0;
    }
    if (err != 0) fail_output("link " + from.string() + " to it", to.string(), err);
  }
}

}  // namespace

void StagedFolder::remove_stale_staging(const std::string& dir) {
  std::error_code ec;
  const fs::path d = fs::weakly_canonical(dir, ec);
  if (ec) return;
  const std::string prefix = sibling_prefix(d);
  for (fs::directory_iterator it(d.parent_path(), ec), end; !ec && it != end; it.increment(ec))
    if (is_named_by_a_process(it->path().filename().string(), prefix)) {
      spdlog::info("removing {}, left by a writer that did not finish", it->path().string());
      remove_leftover(it->path().string());
    }
  for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec))
    if (is_named_by_a_process(it->path().filename().string(), kInsidePrefix)) remove_leftover(it->path().string());
  try {
    remove_stale_temporaries(d.string());
  } catch (const OutputError& e) {
    spdlog::warn("{} (left for the next writer to remove)", e.what());
  }
}

StagedFolder StagedFolder::begin(const std::string& dir) {
  std::error_code ec;
  const fs::path d = fs::canonical(dir, ec);
  if (ec) fail_output("stage the new contents of the folder", dir, ec.value());
  remove_stale_staging(d.string());
  const std::string pid = std::to_string(::getpid());
  // One rename swaps two siblings on one file system, neither holding the
  // current directory (it would move into the old contents, then be removed).
  const fs::path parent = d.parent_path();
  struct stat ds {}, ps {};
  const fs::path cwd = fs::current_path(ec);
  bool sibling = parent != d && ::stat(d.c_str(), &ds) == 0 && ::stat(parent.c_str(), &ps) == 0 &&
                 ds.st_dev == ps.st_dev && !(!cwd.empty() && is_within(cwd, d));
  if (sibling) {
    const fs::path staging = parent / (sibling_prefix(d) + pid);
    int err = fault_point("mkdir", staging.string());
    if (err == 0 && ::mkdir(staging.c_str(), 0700) != 0) err = errno;
    if (err == 0) {
      ::chmod(staging.c_str(), ds.st_mode & 07777);  // the folder keeps its permissions across the swap
      return StagedFolder(d.string(), staging.string(), false);
    }
    if (err != EACCES && err != EPERM && err != EROFS) fail_output("create the staging folder", staging.string(), err);
    spdlog::debug("cannot stage beside {} ({}): staging inside it", d.string(), std::strerror(err));
  }
  const fs::path staging = d / (kInsidePrefix + pid);
  int err = fault_point("mkdir", staging.string());
  if (err == 0 && ::mkdir(staging.c_str(), 0755) != 0) err = errno;
  if (err != 0) fail_output("create the staging folder", staging.string(), err);
  return StagedFolder(d.string(), staging.string(), true);
}

void StagedFolder::carry_over(const std::function<bool(const std::string&)>& carry) {
  carry_ = carry;
  if (inside_) return;  // the carried entries stay where they are
  std::error_code ec;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name == ".lock" || carry(name)) link_tree(it->path(), fs::path(staging_) / name);
  }
  if (ec) fail_output("read the folder", dir_, ec.value());
}

bool StagedFolder::carried(const std::string& name) const {
  return name == ".lock" || is_named_by_a_process(name, kInsidePrefix) || (carry_ && carry_(name));
}

void StagedFolder::publish_entry_by_entry() {
  spdlog::warn("{} cannot be replaced as a whole with one rename: its entries are replaced one at a time", dir_);
  std::error_code ec;
  std::vector<fs::path> old, fresh;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec))
    if (!carried(it->path().filename().string())) old.push_back(it->path());
  for (fs::directory_iterator it(staging_, ec), end; !ec && it != end; it.increment(ec))
    if (inside_ || !carried(it->path().filename().string())) fresh.push_back(it->path());
  for (const auto& p : old) remove_output(p.string());
  for (const auto& p : fresh) rename_output(p.string(), (fs::path(dir_) / p.filename()).string());
  remove_output(staging_);
  staging_.clear();
}

void StagedFolder::publish() {
  if (!inside_) {
    int err = fault_point("exchange", dir_);
    if (err == 0 && ::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE) != 0) err = errno;
    if (err == 0) {
      // The previous contents now lie at the staging name.
      const std::string old = staging_;
      staging_.clear();
      remove_leftover(old);  // the new contents are in place: a failure here only leaves the old ones aside
      return;
    }
    if (err != EINVAL && err != ENOSYS && err != ENOTSUP && err != EXDEV && err != EBUSY)
      fail_output("swap in " + staging_, dir_, err);
  }
  publish_entry_by_entry();
}

StagedFolder::StagedFolder(StagedFolder&& other) noexcept
    : dir_(std::move(other.dir_)), staging_(std::move(other.staging_)), inside_(other.inside_),
      carry_(std::move(other.carry_)) {
  other.staging_.clear();
}

StagedFolder::~StagedFolder() {
  if (staging_.empty()) return;
  std::error_code ignored;
  fs::remove_all(staging_, ignored);  // a failed or abandoned replacement leaves nothing behind
}

}  // namespace mm::exp
