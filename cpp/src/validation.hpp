#pragma once
//! Internal: the messages of the validate() functions (setup time only, never in the real-time step).
//! Every message names the field, the allowed bound and the value with its unit:
//!   "PostureOptimizationOptions.dt must be finite and > 0, got -0.001 s".

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace natmotion::validation {

//! A value as the messages print it: 6 significant digits, nan, inf.
inline std::string number(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

//! "<field> must be <bound>, got <value> <unit>".
[[noreturn]] inline void fail(const std::string& field, const std::string& bound, const std::string& value,
                              const char* unit = "") {
    throw std::invalid_argument(field + " must be " + bound + ", got " + value +
                                (*unit ? std::string(" ") + unit : ""));
}

inline void positive(const std::string& field, double v, const char* unit = "") {
    if (!(v > 0.0 && std::isfinite(v))) fail(field, "finite and > 0", number(v), unit);
}

inline void non_negative(const std::string& field, double v, const char* unit = "") {
    if (!(v >= 0.0 && std::isfinite(v))) fail(field, "finite and >= 0", number(v), unit);
}

//! > 0, infinity allowed (a bound switched off).
inline void positive_or_infinite(const std::string& field, double v, const char* unit = "") {
    if (!(v > 0.0) || std::isnan(v)) fail(field, "> 0 (inf: no bound)", number(v), unit);
}

//! 0 < v <= upper.
inline void positive_at_most(const std::string& field, double v, double upper, const char* unit = "") {
    if (!(v > 0.0 && v <= upper)) fail(field, "finite and > 0 (at most " + number(upper) + ")", number(v), unit);
}

//! lower < v <= upper.
inline void in_half_open(const std::string& field, double v, double lower, double upper, const char* unit = "") {
    if (!(v > lower && v <= upper)) fail(field, "in (" + number(lower) + ", " + number(upper) + "]", number(v), unit);
}

//! lower <= v <= upper.
inline void in_closed(const std::string& field, double v, double lower, double upper, const char* unit = "") {
    if (!(v >= lower && v <= upper))
        fail(field, "finite in [" + number(lower) + ", " + number(upper) + "]", number(v), unit);
}

inline void at_least(const std::string& field, int v, int lower) {
    if (v < lower) fail(field, ">= " + std::to_string(lower), std::to_string(v));
}

}  // namespace natmotion::validation
