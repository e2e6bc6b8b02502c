#include "umCliProgress.h"

#include "umProcessStats.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkSmartPointer.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace umCli
{
namespace
{
void onProgress(vtkObject*, unsigned long, void* clientData, void* callData)
{
  (void)clientData;
  if (callData)
  {
    Progress::instance().update(*static_cast<double*>(callData));
  }
}

/// KiB to MiB, keeping "unknown" (-1) as -1.
double mib(long kib)
{
  return kib < 0 ? -1.0 : static_cast<double>(kib) / 1024.0;
}
} // namespace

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
  return mib(um::residentKiB());
}

double peakRssMiB()
{
  return mib(um::peakResidentKiB());
}

StageMeter::StageMeter(std::string name)
  : Name(std::move(name))
{
  // VmHWM reset to the current RSS: the peak read at the end is then this stage's peak.
  this->Reset = um::resetPeakResident();
  this->Start = std::chrono::steady_clock::now();
}

StageRecord StageMeter::stop(const std::string& result)
{
  StageRecord r;
  r.name = this->Name;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - this->Start).count();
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
