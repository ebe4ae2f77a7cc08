# SPDX-License-Identifier: MIT
find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: one binary, each TEST discovered as its own CTest case.
file(GLOB IRT_UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
if(NOT IRT_UNIT_SOURCES)
    return()
endif()
add_executable(irt_unit_tests ${IRT_UNIT_SOURCES})
target_link_libraries(irt_unit_tests PRIVATE irt_core irt_warnings GTest::gtest_main
                      PkgConfig::OIIO embree)
target_compile_definitions(irt_unit_tests PRIVATE
    IRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" IRT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(irt_unit_tests DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600 LABELS unit)

if(IRT_FUZZ)
    # Coverage feedback from the library, not just from the fuzz target itself.
    target_compile_options(irt_core PRIVATE -fsanitize=fuzzer-no-link)
    file(GLOB IRT_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/*.cpp)
    foreach(src ${IRT_FUZZ_SOURCES})
        get_filename_component(name ${src} NAME_WE)
        add_executable(${name} ${src})
        target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
        target_link_options(${name} PRIVATE -fsanitize=fuzzer)
        target_link_libraries(${name} PRIVATE irt_core)
    endforeach()
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/cli_tests.cmake OPTIONAL)

# Studio tests: QTest suites, one executable per tests/ui/*_test.cpp (each ends in
# QTEST_MAIN), run headless on Qt's offscreen platform.
file(GLOB IRT_UI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ui/*_test.cpp)
if(IRT_BUILD_STUDIO AND TARGET irt_ui)
    # Everything the tests labelled `ui` run, for a sanitizer build that makes only these.
    add_custom_target(irt_ui_tests)
    if(TARGET irt-studio)
        add_dependencies(irt_ui_tests irt-studio)
    endif()
    foreach(src ${IRT_UI_TEST_SOURCES})
        get_filename_component(name ${src} NAME_WE)
        add_executable(${name} ${src})
        add_dependencies(irt_ui_tests ${name})
        set_target_properties(${name} PROPERTIES AUTOMOC ON)
        target_link_libraries(${name} PRIVATE irt_ui irt_warnings Qt6::Test)
        target_compile_definitions(${name} PRIVATE IRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
            IRT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
        add_test(NAME ui.${name} COMMAND ${name})
        set_tests_properties(ui.${name} PROPERTIES LABELS ui TIMEOUT 600
            ENVIRONMENT "QT_QPA_PLATFORM=offscreen;IRT_STUDIO_NO_AUTOSAVE_PROMPT=1")
    endforeach()
    # The viewport's panes as a desktop draws them, with OpenGL (Mesa under Xvfb): the
    # offscreen platform above has no OpenGL, so the panes there draw with QPainter.
    find_program(IRT_XVFB_RUN xvfb-run)
    if(IRT_XVFB_RUN AND TARGET viewport_widget_test)
        add_test(NAME ui.viewport_widget_test.opengl
            COMMAND ${IRT_XVFB_RUN} -a -s "-screen 0 1280x1024x24"
                $<TARGET_FILE:viewport_widget_test>)
        set_tests_properties(ui.viewport_widget_test.opengl PROPERTIES LABELS ui TIMEOUT 600
            ENVIRONMENT "QT_QPA_PLATFORM=xcb;IRT_STUDIO_NO_AUTOSAVE_PROMPT=1;IRT_EXPECT_OPENGL_PANES=1")
    endif()
endif()

# `irt-studio --screenshot` on a scene that loads but cannot be built says why at once (it
# waited 120 s for a frame) and writes nothing.
if(IRT_BUILD_STUDIO AND TARGET irt-studio)
    set(shot ${CMAKE_CURRENT_BINARY_DIR}/unbuildable-screenshot.png)
    add_test(NAME ui.screenshot_of_an_unbuildable_scene
        COMMAND ${CMAKE_COMMAND}
            "-DCMD=$<TARGET_FILE:irt-studio>|${CMAKE_CURRENT_SOURCE_DIR}/data/unbuildable/sphere_beyond_1e15.json|--screenshot|${shot}"
            -DCODE=1 "-DREGEX=cannot render the scene: .*objects\\[0\\]: .*beyond the 1e15"
            -DABSENT=${shot} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.cmake)
    set_tests_properties(ui.screenshot_of_an_unbuildable_scene PROPERTIES LABELS ui TIMEOUT 60
        ENVIRONMENT "QT_QPA_PLATFORM=offscreen;IRT_STUDIO_NO_AUTOSAVE_PROMPT=1")
    # A scene that does not load is named with its error (file:line:col: path: what), and
    # a bad flag with its own, both with status 2 like any bad input.
    add_test(NAME ui.screenshot_of_a_bad_scene
        COMMAND ${CMAKE_COMMAND}
            "-DCMD=$<TARGET_FILE:irt-studio>|${CMAKE_CURRENT_SOURCE_DIR}/data/bad_scenes/negative_radius.json|--screenshot|${shot}"
            -DCODE=2 "-DREGEX=cannot open .*negative_radius.json: .*negative_radius.json:7:72: objects\\[0\\].radius: expected a positive number"
            -DABSENT=${shot} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.cmake)
    add_test(NAME ui.studio_bad_flag
        COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:irt-studio>|--no-such-flag" -DCODE=2
            "-DREGEX=irt-studio: Unknown option 'no-such-flag'.*irt-studio --help"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.cmake)
    add_test(NAME ui.screenshot_into_a_missing_folder
        COMMAND ${CMAKE_COMMAND}
            "-DCMD=$<TARGET_FILE:irt-studio>|${CMAKE_CURRENT_SOURCE_DIR}/../scenes/sphere.json|--screenshot|${CMAKE_CURRENT_BINARY_DIR}/no_such_folder/shot.png"
            -DCODE=2 "-DREGEX=--screenshot: cannot write .*shot.png.: its folder does not exist"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.cmake)
    # A pipe (opening it for writing waited for a reader for ever) and a name of no image
    # type are refused before anything renders.
    set(pipe_shot ${CMAKE_CURRENT_BINARY_DIR}/shot-pipe.png)
    if(NOT EXISTS ${pipe_shot})
        execute_process(COMMAND mkfifo ${pipe_shot})
    endif()
    add_test(NAME ui.screenshot_into_a_pipe
        COMMAND ${CMAKE_COMMAND}
            "-DCMD=$<TARGET_FILE:irt-studio>|${CMAKE_CURRENT_SOURCE_DIR}/../scenes/sphere.json|--screenshot|${pipe_shot}"
            -DCODE=2 "-DREGEX=--screenshot: cannot write .*shot-pipe.png.: it is not a regular file"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.cmake)
    add_test(NAME ui.screenshot_of_no_image_type
        COMMAND ${CMAKE_COMMAND}
            "-DCMD=$<TARGET_FILE:irt-studio>|${CMAKE_CURRENT_SOURCE_DIR}/../scenes/sphere.json|--screenshot|${CMAKE_CURRENT_BINARY_DIR}/shot.txt"
            -DCODE=2 "-DREGEX=--screenshot: cannot write .*shot.txt.: its extension names no image type"
            -DABSENT=${CMAKE_CURRENT_BINARY_DIR}/shot.txt -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.cmake)
    # A --select name that no object has is a bad flag too, not a silent no-op.
    add_test(NAME ui.select_an_unknown_object
        COMMAND ${CMAKE_COMMAND}
            "-DCMD=$<TARGET_FILE:irt-studio>|${CMAKE_CURRENT_SOURCE_DIR}/../scenes/sphere.json|--select|nosuchobject|--screenshot|${shot}"
            -DCODE=2 "-DREGEX=irt-studio: --select: no object is called 'nosuchobject' in .*sphere.json"
            -DABSENT=${shot} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.cmake)
    # Every debug view of the toolbar can be asked for on the command line.
    set(spans_shot ${CMAKE_CURRENT_BINARY_DIR}/spans-screenshot.png)
    add_test(NAME ui.screenshot_of_the_spans_view
        COMMAND ${CMAKE_COMMAND}
            "-DCMD=$<TARGET_FILE:irt-studio>|${CMAKE_CURRENT_SOURCE_DIR}/../scenes/sphere.json|--debug-view|spans|--screenshot|${spans_shot}"
            -DCODE=0 -DWROTE=${spans_shot} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.cmake)
    set_tests_properties(ui.screenshot_of_a_bad_scene ui.studio_bad_flag
        ui.screenshot_into_a_missing_folder ui.screenshot_into_a_pipe
        ui.screenshot_of_no_image_type ui.select_an_unknown_object
        ui.screenshot_of_the_spans_view PROPERTIES LABELS ui
        TIMEOUT 60 ENVIRONMENT "QT_QPA_PLATFORM=offscreen;IRT_STUDIO_NO_AUTOSAVE_PROMPT=1")
    # A platform that does not start (an unreachable DISPLAY, an unknown QT_QPA_PLATFORM) is
    # named, with status 2: not Qt's abort.
    add_test(NAME ui.studio_without_a_working_platform
        COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:irt-studio>" -DCODE=2
            "-DREGEX=cannot open a window \\(DISPLAY=[^,]*, QT_QPA_PLATFORM=no_such_platform\\)"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.cmake)
    set_tests_properties(ui.studio_without_a_working_platform PROPERTIES LABELS ui TIMEOUT 60
        ENVIRONMENT "QT_QPA_PLATFORM=no_such_platform;IRT_STUDIO_NO_AUTOSAVE_PROMPT=1")
endif()

# The Debian package (CPack) holds what it should.
if(IRT_BUILD_STUDIO)
    add_test(NAME packaging.deb
        COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/packaging_test.sh ${PROJECT_BINARY_DIR})
    set_tests_properties(packaging.deb PROPERTIES LABELS packaging TIMEOUT 300 RUN_SERIAL ON)
endif()
