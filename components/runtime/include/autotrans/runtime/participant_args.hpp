// The command line of a participant, before its node exists (DDS-free, in the
// parameter library): its parameter file (config/<name>.yaml, or the file after
// --config) read against its schema, then every `--set key=value`; and main()'s
// error handling, which maps a configuration problem to exit code 2.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "autotrans/runtime/params.hpp"

namespace autotrans::runtime {

// Consumes --config FILE and --set key=value from args (the rest stays, in order).
// Throws ConfigError (file, line, key) for an unknown key, a wrong type or range.
Params load_participant_params(const ParamSchema& schema, const std::string& default_file,
                               std::vector<std::string>& args);

// main() of a participant: runs run(arguments after argv[0]) and returns its code, or
// the one request_exit() asked for; a ConfigError is printed as "<program>: <what>"
// and exits 2, any other exception exits 1.
int participant_main(const char* program, int argc, char** argv,
                     const std::function<int(std::vector<std::string>)>& run);

}  // namespace autotrans::runtime
