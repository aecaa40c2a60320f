# The Python extension module natmotion._core (built by scikit-build-core, see pyproject.toml).
# Everything installed here belongs to COMPONENT python, so a wheel carries none of the C++ install.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

pybind11_add_module(_core
  module.cpp
  conversions.cpp
  expose_errors.cpp
  expose_model.cpp
  expose_dynamics.cpp
  expose_pose.cpp
  expose_friction.cpp
  expose_measures.cpp
  expose_controller.cpp
  expose_simulation.cpp
  expose_step.cpp
  expose_posture_optimization.cpp
  expose_hands_on_record.cpp
  expose_hands_on.cpp)
target_link_libraries(_core PRIVATE natmotion::natmotion)
target_compile_options(_core PRIVATE -Wall -Wextra)
target_compile_definitions(_core PRIVATE NATMOTION_VERSION="${PROJECT_VERSION}")

install(TARGETS _core LIBRARY DESTINATION natmotion COMPONENT python)
if(BUILD_SHARED_LIBS)
  # The module finds the core beside itself in the installed package, before LD_LIBRARY_PATH: DT_RPATH
  # (--disable-new-dtags), not DT_RUNPATH, which LD_LIBRARY_PATH would override with another build's core.
  set_target_properties(_core PROPERTIES INSTALL_RPATH "$ORIGIN")
  target_link_options(_core PRIVATE "LINKER:--disable-new-dtags")
  install(TARGETS natmotion LIBRARY DESTINATION natmotion COMPONENT python NAMELINK_SKIP)
endif()
install(FILES ${PROJECT_SOURCE_DIR}/models/kuka_lwr4plus.urdf DESTINATION natmotion/data COMPONENT python)
