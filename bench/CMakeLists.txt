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
target_include_directories(natmotion_bench_step PRIVATE ${PROJECT_SOURCE_DIR}/cpp/src)  # internal/dormand_prince.hpp

# The peer, built by `make bench` only (never part of the library): the same DP5 step with Pinocchio's
# ABA, header-only from the `pin` wheel of the test extra, compiled with this build's flags.
set(NATMOTION_PEER_PINOCCHIO_INCLUDE "" CACHE PATH
    "Directory holding Pinocchio's headers (pinocchio/), e.g. <venv site-packages>/cmeel.prefix/include; empty: no peer")
if(NATMOTION_PEER_PINOCCHIO_INCLUDE)
  if(NOT EXISTS "${NATMOTION_PEER_PINOCCHIO_INCLUDE}/pinocchio/algorithm/aba.hpp")
    message(FATAL_ERROR "NATMOTION_PEER_PINOCCHIO_INCLUDE=${NATMOTION_PEER_PINOCCHIO_INCLUDE} holds no pinocchio/algorithm/aba.hpp")
  endif()
  # Only pinocchio/ from that prefix: the Boost it also ships must not shadow Debian's, which odeint uses.
  set(peer_include ${CMAKE_CURRENT_BINARY_DIR}/peer_include)
  file(MAKE_DIRECTORY ${peer_include})
  file(CREATE_LINK ${NATMOTION_PEER_PINOCCHIO_INCLUDE}/pinocchio ${peer_include}/pinocchio SYMBOLIC)
  target_sources(natmotion_bench_step PRIVATE peer_pinocchio.cpp)
  target_include_directories(natmotion_bench_step SYSTEM PRIVATE ${peer_include})
  target_compile_definitions(natmotion_bench_step PRIVATE NATMOTION_BENCH_PEER_PINOCCHIO)
  # The definitions of Pinocchio's pinocchio_headers target (pinocchioTargets.cmake), for its file only.
  set_source_files_properties(peer_pinocchio.cpp PROPERTIES COMPILE_DEFINITIONS
    "BOOST_MPL_LIMIT_LIST_SIZE=30;BOOST_MPL_LIMIT_VECTOR_SIZE=30;BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS;BOOST_FUSION_INVOKE_MAX_ARITY=12")
endif()
