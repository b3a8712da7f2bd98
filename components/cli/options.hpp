// Command-line argument helpers shared by the `autotrans` subcommands. Each takes
// what it finds out of `args`, so that what remains at the end is unknown and can
// be reported. Bad values throw runtime::ConfigError naming the flag (exit 2).
#pragma once

#include <string>
#include <vector>

namespace autotrans::cli {

// Takes "--flag VALUE" out of args; empty when absent.
std::string take_option(std::vector<std::string>& args, const std::string& flag);
// Every "--flag VALUE" (for repeatable flags such as --set), in order.
std::vector<std::string> take_all(std::vector<std::string>& args, const std::string& flag);
bool take_flag(std::vector<std::string>& args, const std::string& flag);
// A finite number, or fallback when absent.
double take_number(std::vector<std::string>& args, const std::string& flag, double fallback);
// Throws ConfigError naming the first argument left over.
void reject_leftovers(const std::vector<std::string>& args, const std::string& command);

}  // namespace autotrans::cli
