#pragma once
// Pieces both benchmark executables share: a value sink, percentiles, JSON escaping, the option
// parser, CPU pinning and loading the robot. `program` names the executable in messages.
#include <sched.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "natmotion/model/model.hpp"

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

//! The command line of a benchmark: flags with a value (integer or text) and switches, `--help`
//! printing `usage`; anything else exits with status 2 and a one-line message naming the argument.
class OptionParser {
public:
    OptionParser(const char* program, std::string usage) : program_(program), usage_(std::move(usage)) {}

    template <class Integer>
    void integer(const char* flag, Integer& target) {
        options_.push_back({flag, true, [this, flag, &target](const char* v) {
                                target = static_cast<Integer>(parse_long(program_, flag, v));
                            }});
    }
    void text(const char* flag, std::string& target) {
        options_.push_back({flag, true, [&target](const char* v) { target = v; }});
    }
    void toggle(const char* flag, bool& target) {
        options_.push_back({flag, false, [&target](const char*) { target = true; }});
    }

    void parse(int argc, char** argv) const {
        for (int i = 1; i < argc; ++i) {
            const std::string arg = argv[i];
            if (arg == "-h" || arg == "--help") {
                std::printf("%s", usage_.c_str());
                std::exit(0);
            }
            const auto option =
                std::find_if(options_.begin(), options_.end(), [&](const Option& o) { return arg == o.flag; });
            if (option == options_.end()) {
                std::fprintf(stderr, "%s: unknown argument '%s' (try --help)\n", program_, arg.c_str());
                std::exit(2);
            }
            if (option->takes_value && i + 1 >= argc) {
                std::fprintf(stderr, "%s: %s needs a value\n", program_, arg.c_str());
                std::exit(2);
            }
            option->apply(option->takes_value ? argv[++i] : nullptr);
        }
    }

    //! Exit with status 2 and `message` unless `ok`.
    void require(bool ok, const char* message) const {
        if (ok) return;
        std::fprintf(stderr, "%s: %s\n", program_, message);
        std::exit(2);
    }

private:
    struct Option {
        std::string flag;
        bool takes_value;
        std::function<void(const char*)> apply;
    };
    const char* program_;
    std::string usage_;
    std::vector<Option> options_;
};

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

//! The robot from `urdf` (chain ends and locked joints as `options` say), or nullptr after a one-line error.
inline std::shared_ptr<const natmotion::RobotModel> load_model(const char* program, const std::string& urdf,
                                                               const natmotion::ModelOptions& options = {}) {
    try {
        return natmotion::load_urdf_file(urdf, options);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: cannot load %s: %s\n", program, urdf.c_str(), e.what());
        return nullptr;
    }
}

}  // namespace bench
