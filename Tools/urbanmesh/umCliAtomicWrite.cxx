#include "umCliAtomicWrite.h"

#include "umCliFormats.h"
#include "umCliOptions.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace fs = std::filesystem;

namespace umCli
{
namespace
{
// The temporary being written: a fixed buffer, so that a signal handler can read it.
char pendingTemporary[4096] = { 0 };
}

void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write)
{
  const fs::path target(path);
  const std::string tmp = (target.parent_path() /
    ("." + target.stem().string() + ".tmp" + std::to_string(getpid()) +
      target.extension().string()))
                            .string();
  if (tmp.size() + 1 > sizeof(pendingTemporary))
  {
    throw RunError("output path too long: " + inQuotes(path));
  }
  std::strcpy(pendingTemporary, tmp.c_str());
  try
  {
    write(tmp);
    std::error_code ec;
    if (!fs::exists(tmp, ec) || fs::file_size(tmp, ec) == 0)
    {
      throw RunError("cannot write " + inQuotes(path) + ": nothing was written");
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
    {
      throw RunError(
        "cannot rename the temporary file to " + inQuotes(path) + ": " + std::strerror(errno));
    }
    pendingTemporary[0] = '\0';
  }
  catch (...)
  {
    removePendingTemporary();
    throw;
  }
}

void removePendingTemporary()
{
  if (pendingTemporary[0])
  {
    unlink(pendingTemporary); // async-signal-safe
    pendingTemporary[0] = '\0';
  }
}

OutputFile::OutputFile(const std::string& file, const std::string& shownPath, const char* mode)
  : File(std::fopen(file.c_str(), mode))
  , Shown(shownPath)
{
  if (!this->File)
  {
    throw RunError("cannot write " + inQuotes(this->Shown) + ": " + std::strerror(errno));
  }
}

OutputFile::~OutputFile()
{
  if (this->File)
  {
    std::fclose(this->File);
  }
}

void OutputFile::close()
{
  const bool ok = std::ferror(this->File) == 0;
  const int closed = std::fclose(this->File);
  this->File = nullptr;
  if (closed != 0 || !ok)
  {
    throw RunError("cannot write " + inQuotes(this->Shown) + ": " + std::strerror(errno));
  }
}
} // namespace umCli
