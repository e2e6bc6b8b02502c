#include "umCliDiagnostics.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkLogger.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkObjectFactory.h"
#include "vtkOutputWindow.h"

#include <algorithm>
#include <mutex>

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
  s.erase(
    std::unique(s.begin(), s.end(), [](char a, char b) { return a == ' ' && b == ' '; }), s.end());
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
} // namespace umCli
