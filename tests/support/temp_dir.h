#pragma once
// A fresh folder under the system temporary directory, removed with its contents.
#include <string>
#include <vector>

namespace brt::test {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string path(const std::string& name) const { return root_ + "/" + name; }
  // Names of the files in the folder, sorted.
  std::vector<std::string> files() const;

 private:
  std::string root_;
};

}  // namespace brt::test
