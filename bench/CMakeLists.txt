# Micro-benchmarks of the core (C++) algorithms on the KUKA LWR 4+; bench/run_all.py runs them.
add_executable(natmotion_bench bench_core.cpp)
target_link_libraries(natmotion_bench PRIVATE natmotion::natmotion)
target_compile_options(natmotion_bench PRIVATE -Wall -Wextra)
target_compile_definitions(natmotion_bench PRIVATE NATMOTION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
