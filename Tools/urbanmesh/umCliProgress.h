// Progress and measurements of the urbanmesh tool (its diagnostics are in umCliDiagnostics.h):
// - Progress: a bar on a terminal (stderr is a tty), plain "stage: 50%" lines on stdout otherwise
//   (so that stderr holds nothing but the one error line when a stage fails), driven
//   by vtkCommand::ProgressEvent of the filters;
// - StageMeter: wall time and peak resident memory of one stage.
#pragma once

#include <chrono>
#include <string>
#include <vector>

class vtkObject;

namespace umCli
{
/// Progress display for one stage at a time.
class Progress
{
public:
  static Progress& instance();
  void setQuiet(bool quiet) { this->Quiet = quiet; }
  bool quiet() const { return this->Quiet; }

  /// Reports `object`'s ProgressEvents under the name `stage` until finish().
  void attach(vtkObject* object, const std::string& stage);
  void start(const std::string& stage);
  void update(double fraction);
  /// Ends the current stage's bar (newline on a terminal).
  void finish();

private:
  Progress();
  bool Quiet = false;
  bool Terminal = false;
  bool Active = false;
  std::string Stage;
  int LastShown = -1;
};

/// Wall time and peak memory of one stage.
struct StageRecord
{
  std::string name;
  double seconds = 0.0;
  double peakMiB =
    0.0; ///< peak resident set during the stage (VmHWM after a reset), or of the process
  bool peakIsStage = false; ///< false when the kernel could not reset VmHWM: peak of the process
  std::string result;       ///< what the stage made, e.g. "12,345 faces"
};

class StageMeter
{
public:
  /// Starts measuring (resets the kernel's peak-RSS counter when allowed).
  explicit StageMeter(std::string name);
  /// Stops and returns the record.
  StageRecord stop(const std::string& result = std::string());

private:
  std::string Name;
  bool Reset = false;
  std::chrono::steady_clock::time_point Start;
};

/// Current and peak resident memory of the process in MiB (from /proc/self/status, else getrusage).
double currentRssMiB();
double peakRssMiB();

/// "1,234,567"
std::string thousands(long long n);
} // namespace umCli
