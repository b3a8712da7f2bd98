// What the two sides of the Fast DDS <-> Cyclone DDS conformance test agree on:
// topic names, seeds, sample counts, QoS intent, command line and the verdict lines
// the Cyclone peer prints for the Fast DDS side to collect.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

namespace autotrans::interop {

// Per type and direction, this many samples with consecutive seeds: every string
// and sequence outside a sequence then takes each length class (empty, short, long).
inline constexpr int kSamplesPerExchange = 3;

inline constexpr std::string_view kToCycloneTopic = "interop/to_cyclone/";
inline constexpr std::string_view kFromCycloneTopic = "interop/from_cyclone/";

enum class Direction { ToCyclone, FromCyclone };

inline const char* direction_name(Direction d) { return d == Direction::ToCyclone ? "to_cyclone" : "from_cyclone"; }

inline std::string topic_name(Direction d, std::string_view short_name) {
    return std::string(d == Direction::ToCyclone ? kToCycloneTopic : kFromCycloneTopic) + std::string(short_name);
}

constexpr uint64_t fnv1a(std::string_view s) {
    uint64_t h = 0xcbf29ce484222325ULL;
    for (const char c : s) {
        h ^= static_cast<unsigned char>(c);
        h *= 0x100000001b3ULL;
    }
    return h;
}

// seedA (Fast DDS -> Cyclone) and seedB (Cyclone -> Fast DDS) of sample `index` of a type.
constexpr uint64_t sample_seed(std::string_view short_name, Direction d, int index) {
    const uint64_t base = fnv1a(short_name) ^ (d == Direction::ToCyclone ? 0xa5a5a5a5a5a5a5a5ULL : 0x5b5b5b5b5b5b5b5bULL);
    return (base & 0x0000ffffffffffffULL) + static_cast<uint64_t>(index);
}

// Verdict lines of the Cyclone peer on its stdout, one per type it checked:
//   VERDICT to_cyclone <short_name> PASS <detail>
//   VERDICT to_cyclone <short_name> FAIL <detail>
//   VERDICT to_cyclone <short_name> TIMEOUT <detail>
inline constexpr std::string_view kVerdictPrefix = "VERDICT ";

// Command line shared by both programs: --domain N (default 0), --timeout SECONDS
// (default 20: bound on discovery plus all exchanges). Unknown options are left to
// the caller (returns false on a malformed value).
struct CommonOptions {
    int domain = 0;
    double timeout_s = 20.0;
};

inline bool parse_common_option(int argc, char** argv, int& i, CommonOptions& o, bool& handled) {
    handled = false;
    const std::string_view arg = argv[i];
    if ((arg == "--domain" || arg == "--timeout") && i + 1 < argc) {
        char* end = nullptr;
        const char* value = argv[++i];
        if (arg == "--domain") {
            const long d = std::strtol(value, &end, 10);
            if (*end != '\0' || d < 0 || d > 232) return false;
            o.domain = static_cast<int>(d);
        } else {
            const double t = std::strtod(value, &end);
            if (*end != '\0' || !(t > 0.0)) return false;
            o.timeout_s = t;
        }
        handled = true;
    }
    return true;
}

using Clock = std::chrono::steady_clock;

inline std::chrono::nanoseconds remaining(Clock::time_point deadline) {
    const auto left = deadline - Clock::now();
    return left > Clock::duration::zero() ? std::chrono::duration_cast<std::chrono::nanoseconds>(left)
                                          : std::chrono::nanoseconds::zero();
}

}  // namespace autotrans::interop
