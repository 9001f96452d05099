// A command's output files as one transaction. Files are written into a staging folder of
// their own (unique per run: ".shadelab-staging-<pid>-<random>" inside the output folder, or
// inside its first existing ancestor), and commit() moves every file in it into place with
// SIGINT/SIGTERM held off. A run that fails, throws or is interrupted by SIGINT/SIGTERM leaves
// the output folder as it was: the destructor, or the signal handler, deletes the staging
// folder. Concurrent runs on one output path stage apart, and each final rename is atomic, so
// every file is whole and from one run.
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
  std::string stage(const std::string& relative);
  // The staging folder itself (made on demand), for a tool that writes several files there.
  const std::string& stagingFolder();
  const std::string& root() const { return root_; }
  // Moves every file under the staging folder to the same place under root, replacing files
  // of the same name; returns the final paths in the order staged (then any others). Throws
  // Error, moving nothing, when a target is a folder or cannot be made.
  std::vector<std::string> commit();

 private:
  std::string root_, staging_;
  std::vector<std::string> staged_;  // relative paths, in order
  int slot_ = -1;                    // in the signal handler's table
  bool committed_ = false;
};

}  // namespace shadelab
