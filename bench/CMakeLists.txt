# Micro-benchmarks of the core (C++) algorithms on the KUKA LWR 4+; bench/run_all.py runs them.
add_executable(natmotion_bench bench_core.cpp)
target_link_libraries(natmotion_bench PRIVATE natmotion::natmotion)
target_compile_options(natmotion_bench PRIVATE -Wall -Wextra)
target_compile_definitions(natmotion_bench PRIVATE NATMOTION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The 1 ms real-time step (RealtimeStep::step) against a DP5 step of the dynamics alone, and its cost split.
# Boost.Odeint is header-only (libboost-dev), as for cpp/src/simulation.cpp.
add_executable(natmotion_bench_step bench_step.cpp)
target_link_libraries(natmotion_bench_step PRIVATE natmotion::natmotion)
target_compile_options(natmotion_bench_step PRIVATE -Wall -Wextra)
target_compile_definitions(natmotion_bench_step PRIVATE NATMOTION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
