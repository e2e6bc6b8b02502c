// The subcommands of the urbanmesh tool. Each takes the whole argv and the index of its first
// argument, returns the exit code, and throws UsageError / RunError on failure.
#pragma once

#include <string>

namespace umCli
{
int commandPipeline(int argc, char** argv, int first);
int commandReconstruct(int argc, char** argv, int first);
int commandFeatures(int argc, char** argv, int first);
int commandDecimate(int argc, char** argv, int first);
int commandLod(int argc, char** argv, int first);
int commandCompare(int argc, char** argv, int first);
int commandConvert(int argc, char** argv, int first);
int commandInfo(int argc, char** argv, int first);
int commandExport(int argc, char** argv, int first); // umCliExport.cxx

/// Applies --threads/--quiet and handles --help (prints it, returns true: exit 0).
class Options;
bool handleCommon(Options& options, int argc, char** argv, int first);
/// Prints one "stage  time  memory  result" table.
struct StageRecord;
void printStageTable(const StageRecord* records, int count);
} // namespace umCli
