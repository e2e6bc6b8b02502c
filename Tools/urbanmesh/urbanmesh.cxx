// urbanmesh: command-line front end of the UrbanMesh filters.
//   urbanmesh pipeline [IN] [-o OUT] [options]
//   urbanmesh reconstruct|features|decimate IN -o OUT [options]
//   urbanmesh lod IN OUT_PREFIX [--levels F,F,...] [options]
//   urbanmesh compare REF CMP [options] [-o OUT]
// main(): diagnostics set-up, dispatch to a subcommand, and the one-line error policy:
// every failure prints exactly one "urbanmesh: error: ..." line on stderr and exits non-zero
// (2 for bad arguments, 1 for anything else).
#include "umCliAtomicWrite.h"
#include "umCliCommands.h"
#include "umCliDiagnostics.h"
#include "umCliFormats.h"
#include "umCliOptions.h"
#include "umCliProgress.h"

#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <unistd.h>

namespace
{
struct Command
{
  const char* name;
  const char* summary;
  int (*run)(int, char**, int);
};

const Command commands[] = {
  { "pipeline",
    "reconstruct -> features -> decimate -> compare, with a summary (default input: a synthetic "
    "building)",
    umCli::commandPipeline },
  { "reconstruct", "screened Poisson surface of a point cloud", umCli::commandReconstruct },
  { "features", "mark corners, edges and boundaries (IsFeature)", umCli::commandFeatures },
  { "decimate", "feature-preserving quadric decimation", umCli::commandDecimate },
  { "lod", "levels of detail from one decimation run, one file a level", umCli::commandLod },
  { "compare", "Hausdorff / mean / RMS distances between two surfaces", umCli::commandCompare },
  { "convert", "read any supported format, write another", umCli::commandConvert },
  { "info", "points, faces, bounds and arrays of inputs", umCli::commandInfo },
  { "export", "levels of detail as .glb (Draco) and a 3D Tiles tileset.json",
    umCli::commandExport },
};

void printHelp()
{
  std::cout
    << "Usage: urbanmesh COMMAND [options]    (urbanmesh COMMAND --help for its options)\n\n"
       "Feature-preserving reconstruction and decimation of urban meshes (UrbanMesh filters).\n\n"
       "Commands:\n";
  for (const Command& c : commands)
  {
    std::printf("  %-12s %s\n", c.name, c.summary);
  }
  std::cout << "\n"
            << umCli::formatsHelp()
            << "Common options: --threads N (0: all cores), --quiet/-q, --help/-h.\n"
               "Exit status: 0 success, 1 failure, 2 bad arguments.\n";
  std::fflush(stdout);
}

volatile sig_atomic_t stderrIsTerminal = 0;

void onSignal(int sig)
{
  umCli::removePendingTemporary();
  // On a terminal, first end the progress bar's line.
  const char msg[] = "\nurbanmesh: error: interrupted\n";
  const int skip = stderrIsTerminal ? 0 : 1;
  ssize_t ignored = write(STDERR_FILENO, msg + skip, sizeof(msg) - 1 - skip);
  (void)ignored;
  _exit(128 + sig);
}

int fail(const char* what, int code)
{
  umCli::Progress::instance().finish();
  std::cout.flush();
  std::fflush(stdout);
  std::fprintf(stderr, "urbanmesh: error: %s\n", what);
  return code;
}
} // namespace

int main(int argc, char** argv)
{
  stderrIsTerminal = isatty(STDERR_FILENO) ? 1 : 0;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGHUP, onSignal);
  umCli::installDiagnostics();
  try
  {
    if (argc < 2)
    {
      throw umCli::UsageError("no command given (see urbanmesh --help)");
    }
    const std::string name = argv[1];
    if (name == "--help" || name == "-h" || name == "help")
    {
      printHelp();
      return 0;
    }
    if (name == "--version")
    {
      std::cout << "urbanmesh 0.1.0\n";
      return 0;
    }
    for (const Command& c : commands)
    {
      if (name == c.name)
      {
        const int code = c.run(argc, argv, 2);
        std::cout.flush();
        for (const std::string& w : umCli::takeWarnings())
        {
          std::fprintf(stderr, "urbanmesh: warning: %s\n", w.c_str());
        }
        return code;
      }
    }
    if (!name.empty() && name[0] == '-')
    {
      throw umCli::UsageError(
        "unknown option '" + name + "' before a command (see urbanmesh --help)");
    }
    throw umCli::UsageError("unknown command '" + name + "' (see urbanmesh --help)");
  }
  catch (const umCli::UsageError& e)
  {
    return fail(e.what(), 2);
  }
  catch (const std::bad_alloc&)
  {
    umCli::removePendingTemporary();
    return fail("out of memory", 1);
  }
  catch (const std::exception& e)
  {
    umCli::removePendingTemporary();
    return fail(e.what(), 1);
  }
}
