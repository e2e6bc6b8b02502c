// Diagnostics of the urbanmesh tool: VTK's error and warning messages are caught (ErrorEvent and
// WarningEvent observers and a silent vtkOutputWindow) and turned into one-line messages, so that
// VTK never dumps its multi-line reports on the terminal and a failing run prints one line.
#pragma once

#include <string>
#include <vector>

class vtkObject;

namespace umCli
{
/// Installs the silent output window; call once at start-up.
void installDiagnostics();

/// Attaches error and warning observers to `object` (a filter, reader or writer). The first error
/// message of the run is kept (see lastError()).
void watch(vtkObject* object);

/// The first VTK error caught since the last clearErrors(), reduced to one line; empty if none.
std::string lastError();
void clearErrors();

/// Adds a warning of the tool itself; warnings are printed (one line each) only on success,
/// so that a failing run prints nothing but its error.
void addWarning(const std::string& text);

/// Warnings caught so far (one line each, duplicates removed), printed on success.
std::vector<std::string> takeWarnings();

/// The first warning of an object-less helper (vtkGenericWarningMacro) since clearErrors().
std::string lastGenericWarning();

/// Messages that reached the output window (from objects without observers, e.g. executives).
std::string lastOutputWindowError();

/// Reduces a VTK message ("ERROR: In file, line N\nvtkClass (0x..): text\n\n") to "text" on one
/// line.
std::string oneLine(const std::string& vtkMessage);
} // namespace umCli
