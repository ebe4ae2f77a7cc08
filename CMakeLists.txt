# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(irt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(IRT_WERROR "Treat warnings as errors" OFF)
option(IRT_BUILD_TESTS "Build the test suite" ON)
option(IRT_BUILD_STUDIO "Build irt-studio, the Qt 6 workstation" ON)
option(IRT_FUZZ "Build libFuzzer targets (needs clang)" OFF)
set(IRT_SANITIZE "" CACHE STRING "Sanitizers: empty, 'address;undefined' or 'thread'")

include(cmake/Warnings.cmake)
if(IRT_SANITIZE)
    list(JOIN IRT_SANITIZE "," _irt_san)
    add_compile_options(-fsanitize=${_irt_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
    add_link_options(-fsanitize=${_irt_san})
endif()

find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# OpenImageIO's CMake config on Debian 12 points at a missing /usr/include/opencv4, so use
# its pkg-config module instead.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

if(IRT_BUILD_STUDIO)
    find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Test)
endif()

add_subdirectory(core)
if(IRT_BUILD_STUDIO)
    add_subdirectory(ui)
endif()
add_subdirectory(app)
add_subdirectory(bench)

if(IRT_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()

# Packaging: `cmake --install` and a Debian package (cpack -G DEB) with the studio's
# desktop entry and icon.
if(IRT_BUILD_STUDIO)
    install(FILES packaging/irt-studio.desktop DESTINATION share/applications)
    install(FILES resources/irt-studio.svg DESTINATION share/icons/hicolor/scalable/apps)
endif()
install(DIRECTORY scenes/ DESTINATION share/irt/scenes)
set(CPACK_PACKAGE_NAME irt)
set(CPACK_PACKAGE_VENDOR "irt")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Interpolant ray tracer and its Qt workstation")
set(CPACK_PACKAGE_CONTACT "irt maintainers")
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
include(CPack)
