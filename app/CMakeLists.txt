# SPDX-License-Identifier: MIT
file(GLOB IRT_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/irt/*.cpp)
if(IRT_APP_SOURCES)
    add_executable(irt ${IRT_APP_SOURCES})
    find_package(CLI11 REQUIRED)
    target_link_libraries(irt PRIVATE irt_core irt_warnings CLI11::CLI11)
    install(TARGETS irt RUNTIME DESTINATION bin)
endif()
