// `autotrans security ...`: the DDS-Security documents of config/security.yaml, printed
// for scripts/security-setup to sign (docs/security.md).
#include <cstdio>
#include <string>
#include <vector>

#include "autotrans/runtime/node.hpp"
#include "commands.hpp"
#include "security_policy.hpp"

namespace autotrans::cli {

int security_command(std::vector<std::string> args) {
  std::string policy_file = runtime::config_dir() + "/security.yaml";
  std::string not_before = "2026-01-01T00:00:00", not_after = "2036-01-01T00:00:00";
  std::vector<std::string> positional;
  for (size_t i = 0; i < args.size(); ++i) {
    const bool has_value = i + 1 < args.size();
    if (args[i] == "--policy" && has_value) {
      policy_file = args[++i];
    } else if (args[i] == "--not-before" && has_value) {
      not_before = args[++i];
    } else if (args[i] == "--not-after" && has_value) {
      not_after = args[++i];
    } else if (args[i].rfind("--", 0) == 0) {
      throw runtime::ConfigError("", 0, args[i], "unknown flag (or missing value)");
    } else {
      positional.push_back(args[i]);
    }
  }
  // The validity goes into the permissions XML as it is; a malformed one would make
  // every participant of that identity be refused, so it is checked here.
  for (const std::string* time : {&not_before, &not_after})
    if (time->size() != 19 || (*time)[4] != '-' || (*time)[7] != '-' || (*time)[10] != 'T' || (*time)[13] != ':' ||
        (*time)[16] != ':')
      throw runtime::ConfigError("", 0, time == &not_before ? "--not-before" : "--not-after",
                                 "'" + *time + "' is not a UTC time YYYY-MM-DDThh:mm:ss");
  const std::string what = positional.empty() ? "" : positional[0];
  const SecurityPolicy policy = load_security_policy(policy_file);
  if (what == "identities" && positional.size() == 1) {
    for (const auto& grant : policy.grants) std::printf("%s\n", grant.identity.c_str());
    return 0;
  }
  if (what == "governance" && positional.size() == 1) {
    std::fputs(governance_xml(policy).c_str(), stdout);
    return 0;
  }
  if ((what == "permissions" || what == "subject") && positional.size() == 2) {
    if (!policy.find(positional[1]))
      throw runtime::ConfigError(policy_file, 0, "identities", "no identity '" + positional[1] + "'");
    std::fputs(what == "subject" ? (security_subject(positional[1]) + "\n").c_str()
                                 : permissions_xml(policy, positional[1], not_before, not_after).c_str(),
               stdout);
    return 0;
  }
  std::fprintf(stderr,
               "usage: autotrans security identities | governance | permissions NAME [--not-before T] "
               "[--not-after T] | subject NAME  [--policy FILE]\n");
  return 2;
}

}  // namespace autotrans::cli
