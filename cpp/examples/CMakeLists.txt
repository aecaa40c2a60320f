# Built with the library, or on its own against the installed package (tests/downstream does that).
if(NOT TARGET natmotion::natmotion)
  find_package(natmotion CONFIG REQUIRED)
endif()
add_executable(natmotion_realtime_loop realtime_loop.cpp)
target_link_libraries(natmotion_realtime_loop PRIVATE natmotion::natmotion)
install(TARGETS natmotion_realtime_loop RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cpp)
