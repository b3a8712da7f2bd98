#include "options.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "autotrans/runtime/params.hpp"

namespace autotrans::cli {

using runtime::ConfigError;

std::string take_option(std::vector<std::string>& args, const std::string& flag) {
  auto it = std::find(args.begin(), args.end(), flag);
  if (it == args.end()) return "";
  if (it + 1 == args.end()) throw ConfigError("", 0, flag, "needs a value");
  std::string value = *(it + 1);
  args.erase(it, it + 2);
  return value;
}

std::vector<std::string> take_all(std::vector<std::string>& args, const std::string& flag) {
  std::vector<std::string> values;
  for (auto it = std::find(args.begin(), args.end(), flag); it != args.end();
       it = std::find(args.begin(), args.end(), flag)) {
    if (it + 1 == args.end()) throw ConfigError("", 0, flag, "needs a value");
    values.push_back(*(it + 1));
    args.erase(it, it + 2);
  }
  return values;
}

bool take_flag(std::vector<std::string>& args, const std::string& flag) {
  auto it = std::find(args.begin(), args.end(), flag);
  if (it == args.end()) return false;
  args.erase(it);
  return true;
}

double take_number(std::vector<std::string>& args, const std::string& flag, double fallback) {
  const std::string text = take_option(args, flag);
  if (text.empty()) return fallback;
  try {
    size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size() && std::isfinite(value)) return value;
  } catch (const std::exception&) {
  }
  throw ConfigError("", 0, flag, "expected a number, got '" + text + "'");
}

void reject_leftovers(const std::vector<std::string>& args, const std::string& command) {
  if (!args.empty()) {
    throw ConfigError("", 0, args.front(), "unknown option or argument (see `autotrans " + command + " --help`)");
  }
}

}  // namespace autotrans::cli
