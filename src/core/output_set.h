// A command's output files as one transaction. Files are written into a staging folder of
// their own (unique per run: ".shadelab-staging-<pid>-<random>" inside the output folder, or
// inside its first existing ancestor: the file system the outputs go to), and commit() moves
// every file in it into place. A run that fails, throws or is ended by a signal leaves the
// output folder as it was: the destructor, or the signal handler (core/fatal_signals.h),
// deletes the staging folder, and a staging folder whose process died of SIGKILL is deleted by
// the next run that stages beside it. Concurrent runs on one output path stage apart, and each
// final rename is atomic, so every file is whole and from one run.
//
// Outputs are regular files. An existing target that is anything else (a device, a FIFO, a
// socket, a folder) or a symbolic link is refused before anything moves: a link is not followed
// and not replaced (write to the file it points to instead). Symbolic links to folders on the
// way to a target are followed, as any path is. A target whose folder is on another file system
// than the staging folder (a linked subfolder) is first copied to a staging folder there, so
// that every final move is a rename on one file system. A move that fails puts back what the
// moves before it replaced: the outputs are then all old, never a mix.
#pragma once
#include <string>
#include <vector>

namespace shadelab {

class OutputSet {
 public:
  // root: the folder the outputs belong in (need not exist; it is created at commit).
  explicit OutputSet(std::string root);
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  // Where to write the file that will be root/relative (its folders are made in the stage).
  // Throws Error when root/relative cannot be an output (checkTarget).
  std::string stage(const std::string& relative);
  // The staging folder itself (made on demand), for a tool that writes several files there.
  const std::string& stagingFolder();
  const std::string& root() const { return root_; }
  // Throws Error "PATH: is a FIFO ..." when root/relative exists and is not a regular file, or
  // a folder on its way is a file: what commit() would refuse, said before the work is done.
  void checkTarget(const std::string& relative) const;
  // Moves every file under the staging folder to the same place under root, replacing files
  // of the same name; returns the final paths in the order staged (then any others). Throws
  // Error, with the outputs as they were, when a target cannot be replaced or a move fails.
  std::vector<std::string> commit();

  // Tests only: the move after the first n fails (as a full or read-only disk would).
  void failAfterMovesForTest(int n) { failAfter_ = n; }

 private:
  std::string shown(const std::string& relative) const;  // the target as errors name it

  std::string root_, staging_, stageRoot_;  // stageRoot_: where root maps, inside staging_
  bool given_ = true;  // false: root was "" (the current folder), and targets are named bare
  std::vector<std::string> staged_;  // relative paths, in order
  std::vector<std::string> extraStaging_;  // on other file systems, made by commit
  std::vector<int> extraSlots_;
  int slot_ = -1;                    // in the signal handler's table
  int failAfter_ = -1;
  bool committed_ = false;
};

// Deletes, directly in dir, the staging folders (".shadelab-staging-<pid>-...") and partial
// files (".<name>.partial.<pid>...") of shadelab processes that no longer exist (kill(pid, 0)
// fails with ESRCH): what a SIGKILL, a crash or a power cut left behind.
void removeStaleTemporaries(const std::string& dir);

}  // namespace shadelab
