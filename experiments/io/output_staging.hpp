#pragma once
// A results or export folder replaced as a whole, or not at all: the new
// contents are written to a sibling staging folder, .NAME.staging.PID, and
// swapped in with one rename (renameat2 RENAME_EXCHANGE), after which the
// previous contents, now at the staging name, are removed. A reader of DIR
// sees the previous result or the new one, never parts of both; a failure or
// a kill before the swap leaves DIR as it was (docs/experiments.md, "Crash
// safety"). What must outlive a result (the journal, the folder's .lock, files
// that are not outputs) is carried over into the staging folder by hard links
// before the swap, so it is the same files on either side of it.
//
// Where the swap cannot be one rename (the parent is not writable, DIR is a
// mount point or holds the current directory, a file system without
// RENAME_EXCHANGE) the staging folder is inside DIR and its entries are
// renamed in one at a time, with a warning that says so.
#include <functional>
#include <string>

namespace mm::exp {

class StagedFolder {
 public:
  // Begins the next contents of dir, which exists and whose FolderLock the
  // caller holds: removes the staging folders and temporaries a killed writer
  // left (remove_stale_staging), then creates the staging folder.
  static StagedFolder begin(const std::string& dir);

  // Removes the staging folders beside dir (and inside it) and the
  // temporaries in it that a killed writer left; call holding dir's FolderLock.
  static void remove_stale_staging(const std::string& dir);

  const std::string& path() const { return staging_; }  // write the new contents here

  // Hard-links into the staging folder every entry of dir named by carry
  // (a folder: recreated, its files linked), and always dir/.lock.
  void carry_over(const std::function<bool(const std::string& name)>& carry);

  // Swaps the staging folder in and removes the previous contents.
  void publish();

  StagedFolder(StagedFolder&& other) noexcept;
  StagedFolder& operator=(StagedFolder&&) = delete;
  StagedFolder(const StagedFolder&) = delete;
  ~StagedFolder();  // not published: the staging folder is removed

 private:
  StagedFolder(std::string dir, std::string staging, bool inside)
      : dir_(std::move(dir)), staging_(std::move(staging)), inside_(inside) {}
  bool carried(const std::string& name) const;  // an entry of dir_ that outlives the result
  void publish_entry_by_entry();                // where one rename cannot swap the folders
  std::string dir_;      // the folder replaced, canonical
  std::string staging_;  // empty once published or moved from
  bool inside_ = false;  // staged inside dir_: published entry by entry
  std::function<bool(const std::string&)> carry_;  // carry_over's choice
};

}  // namespace mm::exp
