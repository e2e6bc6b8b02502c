#include "umCliProgress.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkLogger.h"
#include "vtkObject.h"
#include "vtkObjectFactory.h"
#include "vtkOutputWindow.h"
#include "vtkSmartPointer.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>

namespace umCli
{
namespace
{
std::mutex messagesMutex;
std::string firstError;
std::string outputWindowError;
std::string genericWarning;
std::vector<std::string> warnings;

} // namespace

void addWarning(const std::string& text)
{
  std::lock_guard<std::mutex> lock(messagesMutex);
  if (std::find(warnings.begin(), warnings.end(), text) == warnings.end())
  {
    warnings.push_back(text);
  }
}

namespace
{

/// Keeps what would be displayed instead of printing it: errors of objects that have no
/// observer (executives, internal helpers) are reported by the tool's own message instead.
class SilentOutputWindow : public vtkOutputWindow
{
public:
  static SilentOutputWindow* New();
  vtkTypeMacro(SilentOutputWindow, vtkOutputWindow);

  void DisplayText(const char* text) override
  {
    if (text)
    {
      // Errors and warnings arrive prefixed "ERROR:" / "Warning:"; keep the first error.
      std::string s(text);
      std::lock_guard<std::mutex> lock(messagesMutex);
      if (s.compare(0, 5, "ERROR") == 0 && outputWindowError.empty())
      {
        outputWindowError = oneLine(s);
      }
    }
  }
  void DisplayErrorText(const char* text) override
  {
    if (text)
    {
      std::lock_guard<std::mutex> lock(messagesMutex);
      if (outputWindowError.empty())
      {
        outputWindowError = oneLine(text);
      }
    }
  }
  void DisplayWarningText(const char*) override {}
  void DisplayGenericWarningText(const char* text) override
  {
    // Helpers without an object (e.g. vtkPLY on a truncated file) warn through here.
    std::lock_guard<std::mutex> lock(messagesMutex);
    if (text && genericWarning.empty())
    {
      genericWarning = oneLine(text);
    }
  }
  void DisplayDebugText(const char*) override {}

protected:
  SilentOutputWindow() = default;
};
vtkStandardNewMacro(SilentOutputWindow);

void onError(vtkObject*, unsigned long, void*, void* callData)
{
  const char* text = static_cast<const char*>(callData);
  std::lock_guard<std::mutex> lock(messagesMutex);
  if (firstError.empty())
  {
    firstError = oneLine(text ? text : "unknown VTK error");
  }
}

void onWarning(vtkObject*, unsigned long, void*, void* callData)
{
  const char* text = static_cast<const char*>(callData);
  if (text)
  {
    addWarning(oneLine(text));
  }
}

void onProgress(vtkObject*, unsigned long, void* clientData, void* callData)
{
  (void)clientData;
  if (callData)
  {
    Progress::instance().update(*static_cast<double*>(callData));
  }
}

double readStatusMiB(const char* key)
{
  std::ifstream status("/proc/self/status");
  std::string line;
  const std::size_t n = std::char_traits<char>::length(key);
  while (std::getline(status, line))
  {
    if (line.compare(0, n, key) == 0)
    {
      std::istringstream is(line.substr(n));
      double kib = 0;
      is >> kib;
      return kib / 1024.0;
    }
  }
  return -1.0;
}
} // namespace

std::string oneLine(const std::string& vtkMessage)
{
  std::string s = vtkMessage;
  // Drop the "ERROR: In file, line N" / "Warning: In file, line N" header line.
  auto startsWith = [&s](const char* prefix) { return s.rfind(prefix, 0) == 0; };
  if (startsWith("ERROR:") || startsWith("Warning:") || startsWith("Generic Warning:"))
  {
    const std::size_t nl = s.find('\n');
    if (nl != std::string::npos)
    {
      s = s.substr(nl + 1);
    }
  }
  // Drop the "vtkClass (0x1234): " object description.
  const std::size_t desc = s.find("): ");
  if (s.compare(0, 3, "vtk") == 0 && desc != std::string::npos && desc < 80)
  {
    s = s.substr(desc + 3);
  }
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  std::replace(s.begin(), s.end(), '\t', ' ');
  s.erase(std::unique(s.begin(), s.end(), [](char a, char b) { return a == ' ' && b == ' '; }),
    s.end());
  while (!s.empty() && (s.back() == ' ' || s.back() == '.'))
  {
    s.pop_back();
  }
  while (!s.empty() && s.front() == ' ')
  {
    s.erase(s.begin());
  }
  return s;
}

void installDiagnostics()
{
  // vtkLogger would print errors and warnings to stderr itself, with timestamps and colours.
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  vtkNew<SilentOutputWindow> window;
  vtkOutputWindow::SetInstance(window);
}

void watch(vtkObject* object)
{
  vtkNew<vtkCallbackCommand> error;
  error->SetCallback(onError);
  object->AddObserver(vtkCommand::ErrorEvent, error);
  vtkNew<vtkCallbackCommand> warning;
  warning->SetCallback(onWarning);
  object->AddObserver(vtkCommand::WarningEvent, warning);
}

std::string lastError()
{
  std::lock_guard<std::mutex> lock(messagesMutex);
  return firstError;
}

void clearErrors()
{
  std::lock_guard<std::mutex> lock(messagesMutex);
  firstError.clear();
  outputWindowError.clear();
  genericWarning.clear();
}

std::string lastGenericWarning()
{
  std::lock_guard<std::mutex> lock(messagesMutex);
  return genericWarning;
}

std::vector<std::string> takeWarnings()
{
  std::lock_guard<std::mutex> lock(messagesMutex);
  std::vector<std::string> result;
  result.swap(warnings);
  return result;
}

std::string lastOutputWindowError()
{
  std::lock_guard<std::mutex> lock(messagesMutex);
  return outputWindowError;
}

Progress& Progress::instance()
{
  static Progress progress;
  return progress;
}

Progress::Progress()
  : Terminal(isatty(STDERR_FILENO) != 0)
{
}

void Progress::attach(vtkObject* object, const std::string& stage)
{
  (void)stage;
  vtkNew<vtkCallbackCommand> cb;
  cb->SetCallback(onProgress);
  object->AddObserver(vtkCommand::ProgressEvent, cb);
}

void Progress::start(const std::string& stage)
{
  this->finish();
  this->Stage = stage;
  this->Active = true;
  this->LastShown = -1;
}

void Progress::update(double fraction)
{
  if (this->Quiet || !this->Active)
  {
    return;
  }
  fraction = std::min(1.0, std::max(0.0, fraction));
  const int percent = static_cast<int>(fraction * 100.0 + 1e-9);
  if (this->Terminal)
  {
    if (percent == this->LastShown)
    {
      return;
    }
    const int width = 30;
    const int filled = static_cast<int>(fraction * width);
    std::fprintf(stderr, "\r%-12s [%s%s] %3d%%", this->Stage.c_str(),
      std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(), percent);
    std::fflush(stderr);
    this->LastShown = percent;
  }
  else
  {
    // Plain lines at every quarter (stdout is flushed first so that lines stay in order).
    const int step = (percent / 25) * 25;
    if (step > this->LastShown && step > 0)
    {
      // On stdout: stderr keeps only errors and warnings when it is not a terminal.
      std::fprintf(stdout, "%s: %d%%\n", this->Stage.c_str(), step);
      std::fflush(stdout);
      this->LastShown = step;
    }
  }
}

void Progress::finish()
{
  if (this->Active && this->Terminal && !this->Quiet && this->LastShown >= 0)
  {
    std::fputc('\n', stderr); // the finished bar stays on screen
    std::fflush(stderr);
  }
  this->Active = false;
  this->LastShown = -1;
}

double currentRssMiB()
{
  return readStatusMiB("VmRSS:");
}

double peakRssMiB()
{
  const double hwm = readStatusMiB("VmHWM:");
  if (hwm >= 0)
  {
    return hwm;
  }
  struct rusage usage;
  if (getrusage(RUSAGE_SELF, &usage) == 0)
  {
    return static_cast<double>(usage.ru_maxrss) / 1024.0; // KiB on Linux
  }
  return -1.0;
}

StageMeter::StageMeter(std::string name)
  : Name(std::move(name))
{
  // Writing 5 to clear_refs resets VmHWM to the current RSS (Linux >= 4.0): the peak read at
  // the end is then this stage's peak.
  std::ofstream clear("/proc/self/clear_refs");
  if (clear)
  {
    clear << "5";
    clear.flush();
    this->Reset = static_cast<bool>(clear);
  }
  this->Start = std::chrono::steady_clock::now();
}

StageRecord StageMeter::stop(const std::string& result)
{
  StageRecord r;
  r.name = this->Name;
  r.seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - this->Start).count();
  r.peakMiB = peakRssMiB();
  r.peakIsStage = this->Reset;
  r.result = result;
  return r;
}

std::string thousands(long long n)
{
  std::string digits = std::to_string(n < 0 ? -n : n);
  std::string out;
  int count = 0;
  for (auto it = digits.rbegin(); it != digits.rend(); ++it)
  {
    if (count && count % 3 == 0)
    {
      out.insert(out.begin(), ',');
    }
    out.insert(out.begin(), *it);
    ++count;
  }
  return n < 0 ? "-" + out : out;
}
} // namespace umCli
