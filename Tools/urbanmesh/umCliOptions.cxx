#include "umCliOptions.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>

namespace umCli
{
namespace
{
// std::from_chars over the whole text (a leading '+' allowed, nothing after the number).
template <class T>
bool parseWhole(const std::string& text, T& value)
{
  if (text.empty())
  {
    return false;
  }
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (*begin == '+')
  {
    ++begin;
  }
  auto result = std::from_chars(begin, end, value);
  return result.ec == std::errc() && result.ptr == end;
}
} // namespace

bool parseDouble(const std::string& text, double& value)
{
  return parseWhole(text, value) && std::isfinite(value);
}

bool parseInteger(const std::string& text, long long& value)
{
  return parseWhole(text, value);
}

Options::Options(std::string command, std::string usage, std::string description)
  : Command(std::move(command))
  , Usage(std::move(usage))
  , Description(std::move(description))
{
}

Options& Options::add(const std::string& name, const std::string& placeholder,
  const std::string& defaultValue, const std::string& help, const std::string& shortName)
{
  this->Specs.push_back({ name, shortName, placeholder, defaultValue, help });
  return *this;
}

Options& Options::flag(
  const std::string& name, const std::string& help, const std::string& shortName)
{
  this->Specs.push_back({ name, shortName, "", "", help });
  return *this;
}

Options& Options::addCommon(bool withOutputFormat)
{
  this->add("threads", "N", "0", "threads per filter; 0 uses every core");
  if (withOutputFormat)
  {
    this->flag("ascii", "write text PLY, VTP or VTK instead of binary (OBJ, OFF, XYZ are text)");
  }
  this->flag("quiet", "no progress output", "q");
  this->flag("help", "show this help and exit", "h");
  return *this;
}

const OptionSpec* Options::find(const std::string& name) const
{
  for (const OptionSpec& s : this->Specs)
  {
    if (s.name == name)
    {
      return &s;
    }
  }
  return nullptr;
}

const OptionSpec& Options::spec(const std::string& name) const
{
  const OptionSpec* s = this->find(name);
  if (!s)
  {
    // A programming error, not a user error; still reported as one line.
    throw RunError("internal: option --" + name + " is not declared for '" + this->Command + "'");
  }
  return *s;
}

void Options::parse(int argc, char** argv, int first)
{
  const std::string where = "urbanmesh " + this->Command;
  bool onlyPositional = false;
  for (int i = first; i < argc; ++i)
  {
    std::string arg = argv[i];
    if (onlyPositional || arg.size() < 2 || arg[0] != '-' ||
      (arg[1] != '-' && !std::isalpha(static_cast<unsigned char>(arg[1]))))
    {
      // "-" alone, "-1.5" and plain words are positional.
      this->Positional.push_back(arg);
      continue;
    }
    if (arg == "--")
    {
      onlyPositional = true;
      continue;
    }
    const OptionSpec* s = nullptr;
    std::string value;
    bool hasInlineValue = false;
    std::string shown = arg;
    if (arg[1] == '-')
    {
      std::string name = arg.substr(2);
      const std::size_t eq = name.find('=');
      if (eq != std::string::npos)
      {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        hasInlineValue = true;
        shown = "--" + name;
      }
      s = this->find(name);
    }
    else if (arg.size() == 2)
    {
      for (const OptionSpec& c : this->Specs)
      {
        if (c.shortName == arg.substr(1))
        {
          s = &c;
        }
      }
    }
    if (!s)
    {
      throw UsageError(
        "unknown option '" + shown + "' for '" + where + "' (see " + where + " --help)");
    }
    if (s->placeholder.empty())
    {
      if (hasInlineValue)
      {
        throw UsageError("option --" + s->name + " takes no value");
      }
      this->Values[s->name] = "1";
      continue;
    }
    if (!hasInlineValue)
    {
      if (i + 1 >= argc)
      {
        throw UsageError("option " + shown + " needs a value (" + s->placeholder + ")");
      }
      value = argv[++i];
    }
    if (value.empty())
    {
      throw UsageError("option " + shown + " needs a value (" + s->placeholder + ")");
    }
    this->Values[s->name] = value;
  }
}

std::string Options::help() const
{
  std::ostringstream os;
  os << "Usage: " << this->Usage << "\n\n" << this->Description << "\n\nOptions:\n";
  for (const OptionSpec& s : this->Specs)
  {
    std::string left = "  ";
    left += s.shortName.empty() ? "    " : "-" + s.shortName + ", ";
    left += "--" + s.name;
    if (!s.placeholder.empty())
    {
      left += " " + s.placeholder;
    }
    os << left;
    const std::size_t column = 30;
    if (left.size() + 2 > column)
    {
      os << "\n" << std::string(column, ' ');
    }
    else
    {
      os << std::string(column - left.size(), ' ');
    }
    os << s.help;
    if (!s.placeholder.empty() && !s.defaultValue.empty())
    {
      os << " [default: " << s.defaultValue << "]";
    }
    os << "\n";
  }
  return os.str();
}

bool Options::given(const std::string& name) const
{
  this->spec(name);
  return this->Values.count(name) > 0;
}

std::string Options::str(const std::string& name) const
{
  const OptionSpec& s = this->spec(name);
  auto it = this->Values.find(name);
  return it != this->Values.end() ? it->second : s.defaultValue;
}

long long Options::integer64(const std::string& name, long long min, long long max) const
{
  const std::string text = this->str(name);
  long long value = 0;
  if (!parseInteger(text, value))
  {
    throw UsageError("option --" + name + ": '" + text + "' is not an integer");
  }
  if (value < min || value > max)
  {
    throw UsageError("option --" + name + ": " + text + " is out of range [" + std::to_string(min) +
      ", " + std::to_string(max) + "]");
  }
  return value;
}

int Options::integer(const std::string& name, long long min, long long max) const
{
  return static_cast<int>(this->integer64(name, min, max));
}

namespace
{
std::string formatNumber(double v)
{
  std::ostringstream os;
  os << v;
  return os.str();
}

double checkNumber(const std::string& name, const std::string& text, double min, double max)
{
  double value = 0;
  if (!parseDouble(text, value))
  {
    throw UsageError("option --" + name + ": '" + text + "' is not a number");
  }
  if (value < min || value > max)
  {
    throw UsageError("option --" + name + ": " + text + " is out of range [" + formatNumber(min) +
      ", " + formatNumber(max) + "]");
  }
  return value;
}
}

double Options::number(const std::string& name, double min, double max) const
{
  return checkNumber(name, this->str(name), min, max);
}

double Options::fraction(const std::string& name, double min, double max) const
{
  const std::string text = this->str(name);
  double value = 0;
  if (parseDouble(text, value) && (value < min || value > max) && value > 1 && value <= 100)
  {
    throw UsageError("option --" + name + ": " + text + " is out of range [" + formatNumber(min) +
      ", " + formatNumber(max) + "]: a fraction, not a percentage (0.05 means 5%)");
  }
  return checkNumber(name, text, min, max);
}

int Options::choice(const std::string& name, const std::vector<std::string>& choices) const
{
  const std::string text = this->str(name);
  std::string list;
  for (std::size_t i = 0; i < choices.size(); ++i)
  {
    if (choices[i] == text)
    {
      return static_cast<int>(i);
    }
    list += (i ? "|" : "") + choices[i];
  }
  throw UsageError("option --" + name + ": '" + text + "' is not one of " + list);
}

std::vector<double> Options::numbers(const std::string& name, double min, double max) const
{
  const std::string text = this->str(name);
  std::vector<double> values;
  std::size_t start = 0;
  while (true)
  {
    const std::size_t comma = text.find(',', start);
    const std::string item =
      text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    values.push_back(checkNumber(name, item, min, max));
    if (comma == std::string::npos)
    {
      break;
    }
    start = comma + 1;
  }
  return values;
}
} // namespace umCli
