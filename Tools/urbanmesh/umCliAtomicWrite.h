// Writing outputs so that a failed or interrupted run leaves nothing behind: the data go to a
// temporary file in the output's directory, renamed onto the output only when complete.
#pragma once

#include <cstdio>
#include <functional>
#include <string>

namespace umCli
{
/// Calls `write(temporary)` with a temporary path next to `path` (".NAME.tmpPID.EXT": the
/// extension stays last, vtkPLYWriter appends ".ply" to names not ending with it), then renames
/// it onto `path`. Throws RunError; on any failure the temporary is removed.
void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write);

/// Removes the temporary file of a write in progress; async-signal-safe (signal handlers).
void removePendingTemporary();

/// A stdio file opened for writing by the tool's own writers; close() checks that every byte
/// was written. Throws RunError naming `shownPath`.
class OutputFile
{
public:
  OutputFile(const std::string& file, const std::string& shownPath, const char* mode);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  std::FILE* get() const { return this->File; }
  void close();

private:
  std::FILE* File;
  std::string Shown;
};
} // namespace umCli
