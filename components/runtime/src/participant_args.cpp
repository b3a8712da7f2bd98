#include "autotrans/runtime/participant_args.hpp"

#include "autotrans/runtime/shutdown.hpp"

#include <cstdio>

namespace autotrans::runtime {

Params load_participant_params(const ParamSchema& schema, const std::string& default_file,
                               std::vector<std::string>& args) {
  std::string file = default_file;
  std::vector<std::string> sets, rest;
  for (size_t i = 0; i < args.size(); ++i) {
    const bool has_value = i + 1 < args.size();
    if ((args[i] == "--config" || args[i] == "--set") && !has_value)
      throw ConfigError("", 0, args[i], "needs a value");
    if (args[i] == "--config") {
      file = args[++i];
    } else if (args[i] == "--set") {
      sets.push_back(args[++i]);
    } else {
      rest.push_back(args[i]);
    }
  }
  args = rest;
  Params params(schema);
  params.load_file(file);
  for (const auto& assignment : sets) params.set_from_string(assignment, "--set");
  return params;
}

int participant_main(const char* program, int argc, char** argv,
                     const std::function<int(std::vector<std::string>)>& run) {
  try {
    const int code = run(std::vector<std::string>(argv + 1, argv + argc));
    return requested_exit_code() != 0 ? requested_exit_code() : code;
  } catch (const ConfigError& error) {
    std::fprintf(stderr, "%s: %s\n", program, error.what());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: %s\n", program, error.what());
    return 1;
  }
}

}  // namespace autotrans::runtime
