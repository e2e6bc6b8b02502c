// Command-line options of the urbanmesh tool: a small declarative parser. Each subcommand lists
// its options (name, value placeholder, default, help); the parser checks what the user typed
// against that list and the typed getters check the values. Every problem is a umCli::UsageError
// whose message is the one line the tool prints.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace umCli
{
/// Bad arguments: unknown option, missing or bad value, wrong number of inputs.
class UsageError : public std::runtime_error
{
public:
  explicit UsageError(const std::string& what)
    : std::runtime_error(what)
  {
  }
};

/// Any other failure (input, output, filter): printed as one line, exit code 1.
class RunError : public std::runtime_error
{
public:
  explicit RunError(const std::string& what)
    : std::runtime_error(what)
  {
  }
};

/// One option. A flag takes no value; an option with a value has a placeholder (e.g. "N").
struct OptionSpec
{
  std::string name;         ///< long name without the dashes, e.g. "depth"
  std::string shortName;    ///< one letter without the dash, or empty
  std::string placeholder;  ///< value placeholder; empty for a flag
  std::string defaultValue; ///< shown in the help; used when the option is not given
  std::string help;
};

/// The options of one subcommand and what was typed.
class Options
{
public:
  Options(std::string command, std::string usage, std::string description);

  /// Declares an option taking a value.
  Options& add(const std::string& name, const std::string& placeholder,
    const std::string& defaultValue, const std::string& help, const std::string& shortName = "");
  /// Declares a flag (no value).
  Options& flag(
    const std::string& name, const std::string& help, const std::string& shortName = "");
  /// Declares the options every subcommand has (--threads, --quiet, --ascii, --help).
  Options& addCommon(bool withOutputFormat);

  /// Parses argv[first..argc); throws UsageError. Positional arguments are kept in order.
  void parse(int argc, char** argv, int first);

  /// The help text: usage, description, options with defaults.
  std::string help() const;

  bool given(const std::string& name) const;
  bool isSet(const std::string& flagName) const { return this->given(flagName); }
  std::string str(const std::string& name) const;
  int integer(const std::string& name, long long min, long long max) const;
  long long integer64(const std::string& name, long long min, long long max) const;
  double number(const std::string& name, double min, double max) const;
  /// number() for a fraction: a value out of range that looks like a percentage (1 to 100) gets
  /// a hint that a fraction is meant.
  double fraction(const std::string& name, double min, double max) const;
  /// One of `choices`; returns its index.
  int choice(const std::string& name, const std::vector<std::string>& choices) const;
  /// Comma-separated numbers, each in [min, max].
  std::vector<double> numbers(const std::string& name, double min, double max) const;

  /// The declaration of option `name`, or nullptr (to declare it again under another name).
  const OptionSpec* declared(const std::string& name) const { return this->find(name); }

  const std::vector<std::string>& positional() const { return this->Positional; }
  const std::string& command() const { return this->Command; }

private:
  const OptionSpec* find(const std::string& name) const;
  const OptionSpec& spec(const std::string& name) const;

  std::string Command;
  std::string Usage;
  std::string Description;
  std::vector<OptionSpec> Specs;
  std::map<std::string, std::string> Values;
  std::vector<std::string> Positional;
};

/// Strict number parsing of a whole string (no trailing characters, finite); false if bad.
bool parseDouble(const std::string& text, double& value);
bool parseInteger(const std::string& text, long long& value);
} // namespace umCli
