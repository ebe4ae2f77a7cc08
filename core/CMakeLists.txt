# SPDX-License-Identifier: MIT
# irt_core: scene description, loader, geometry, base ray tracer, interpolants, the GL id
# buffer. No Qt in here; libEGL and libOSMesa are loaded at run time (dlopen), not linked.
file(GLOB_RECURSE IRT_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(irt_core STATIC ${IRT_CORE_SOURCES})
target_include_directories(irt_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(irt_core
    PUBLIC glm::glm nlohmann_json::nlohmann_json TBB::tbb
    PRIVATE embree PkgConfig::OIIO Threads::Threads ${CMAKE_DL_LIBS} irt_warnings)
target_compile_definitions(irt_core PUBLIC GLM_FORCE_XYZW_ONLY)
