#pragma once
// Pieces both benchmark executables share: a value sink, percentiles, JSON escaping, integer
// options, CPU pinning and loading the robot. `program` names the executable in messages.
#include <sched.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "natmotion/model.hpp"

namespace bench {

//! Keeps a value alive without letting the compiler see what is done with it.
inline volatile double g_sink = 0.0;
inline void keep(double x) { g_sink = g_sink + x; }

//! Nearest-rank percentile of sorted samples (NaN for none).
inline double percentile(const std::vector<double>& sorted, double p) {
    if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
    const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size())));
    return sorted[std::min(sorted.size() - 1, rank == 0 ? 0 : rank - 1)];
}

inline std::string json_escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            out += ' ';
        } else {
            out += c;
        }
    }
    return out;
}

//! The integer value of option `flag`; exits with status 2 on anything else.
inline long parse_long(const char* program, const char* flag, const char* value) {
    char* end = nullptr;
    const long v = std::strtol(value, &end, 10);
    if (!end || *end != '\0') {
        std::fprintf(stderr, "%s: %s needs an integer, got '%s'\n", program, flag, value);
        std::exit(2);
    }
    return v;
}

//! Pin the process to core `cpu` (a warning when not permitted); negative: leave it free.
inline void pin_to_cpu(const char* program, int cpu) {
    if (cpu < 0) return;
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    if (sched_setaffinity(0, sizeof(set), &set) != 0) {
        std::fprintf(stderr, "%s: ", program);
        std::perror("sched_setaffinity");
    }
}

//! The robot from `urdf`, or nullptr after a one-line error.
inline std::shared_ptr<const natmotion::RobotModel> load_model(const char* program, const std::string& urdf) {
    try {
        return natmotion::load_urdf_file(urdf);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: cannot load %s: %s\n", program, urdf.c_str(), e.what());
        return nullptr;
    }
}

}  // namespace bench
