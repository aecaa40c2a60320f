#pragma once
// A minimal test harness: CHECK records failures, main() of each test prints "N passed, N failed".
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <string>
#include <vector>

namespace check {

struct Registry {
    std::vector<std::pair<std::string, std::function<void()>>> tests;
    int failures_in_test = 0;
    static Registry& get() {
        static Registry r;
        return r;
    }
};

struct Register {
    Register(const char* name, std::function<void()> f) { Registry::get().tests.emplace_back(name, std::move(f)); }
};

inline void fail(const char* file, int line, const std::string& what) {
    std::printf("  FAIL %s:%d: %s\n", file, line, what.c_str());
    ++Registry::get().failures_in_test;
}

inline int run_all() {
    int passed = 0, failed = 0;
    for (auto& [name, f] : Registry::get().tests) {
        Registry::get().failures_in_test = 0;
        f();
        if (Registry::get().failures_in_test == 0) {
            ++passed;
            std::printf("ok   %s\n", name.c_str());
        } else {
            ++failed;
            std::printf("FAIL %s\n", name.c_str());
        }
    }
    std::printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}

}  // namespace check

#define CHECK_CONCAT2(a, b) a##b
#define CHECK_CONCAT(a, b) CHECK_CONCAT2(a, b)
#define TEST_CASE(name)                                                                               \
    static void CHECK_CONCAT(test_fn_, __LINE__)();                                                   \
    static check::Register CHECK_CONCAT(test_reg_, __LINE__)(name, CHECK_CONCAT(test_fn_, __LINE__)); \
    static void CHECK_CONCAT(test_fn_, __LINE__)()

#define CHECK(cond)                                          \
    do {                                                     \
        if (!(cond)) check::fail(__FILE__, __LINE__, #cond); \
    } while (0)

// |a - b| <= tol, printing both values on failure.
#define CHECK_NEAR(a, b, tol)                                                                                          \
    do {                                                                                                               \
        const double check_a_ = (a), check_b_ = (b), check_t_ = (tol);                                                 \
        if (!(std::abs(check_a_ - check_b_) <= check_t_)) {                                                            \
            check::fail(__FILE__, __LINE__,                                                                            \
                        std::string(#a " ~ " #b ": ") + std::to_string(check_a_) + " vs " + std::to_string(check_b_) + \
                            " (diff " + std::to_string(check_a_ - check_b_) + ", tol " + std::to_string(check_t_) +    \
                            ")");                                                                                      \
        }                                                                                                              \
    } while (0)

#define CHECK_THROWS(expr)                                                               \
    do {                                                                                 \
        bool check_thrown_ = false;                                                      \
        try {                                                                            \
            (void)(expr);                                                                \
        } catch (...) {                                                                  \
            check_thrown_ = true;                                                        \
        }                                                                                \
        if (!check_thrown_) check::fail(__FILE__, __LINE__, "no exception from " #expr); \
    } while (0)

// expr throws an exception of type Type (or derived) whose what() contains the string `needle`.
#define CHECK_THROWS_WITH(expr, Type, needle)                                                                     \
    do {                                                                                                          \
        bool check_ok_ = false;                                                                                   \
        std::string check_what_ = "no exception";                                                                 \
        try {                                                                                                     \
            (void)(expr);                                                                                         \
        } catch (const Type& check_e_) {                                                                          \
            check_what_ = check_e_.what();                                                                        \
            check_ok_ = check_what_.find(needle) != std::string::npos;                                            \
            if (!check_ok_)                                                                                       \
                check_what_ = "message \"" + check_what_ + "\" does not contain \"" + std::string(needle) + "\""; \
        } catch (const std::exception& check_e_) {                                                                \
            check_what_ = std::string("wrong exception type, what(): ") + check_e_.what();                        \
        } catch (...) {                                                                                           \
            check_what_ = "exception not derived from std::exception";                                            \
        }                                                                                                         \
        if (!check_ok_) check::fail(__FILE__, __LINE__, std::string(#expr " -> " #Type ": ") + check_what_);      \
    } while (0)

// expr throws an exception of type Type (or derived).
#define CHECK_THROWS_AS(expr, Type) CHECK_THROWS_WITH(expr, Type, "")

// cond, with a message printed on failure.
#define CHECK_MSG(cond, msg)                                                           \
    do {                                                                               \
        if (!(cond)) check::fail(__FILE__, __LINE__, std::string(#cond ": ") + (msg)); \
    } while (0)

#define TEST_MAIN() \
    int main() { return check::run_all(); }
