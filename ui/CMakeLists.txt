# SPDX-License-Identifier: MIT
# irt_ui: the Qt 6 widgets of irt-studio (main window, docks, viewport). The renderer and
# the scene model stay in irt_core; this library only presents and edits them.
file(GLOB_RECURSE IRT_UI_SOURCES CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
file(GLOB IRT_UI_RESOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/resources/*.qrc)
list(FILTER IRT_UI_SOURCES INCLUDE REGEX "\\.cpp$|\\.h$")
if(NOT IRT_UI_SOURCES)
    return()
endif()
add_library(irt_ui STATIC ${IRT_UI_SOURCES} ${IRT_UI_RESOURCES})
set_target_properties(irt_ui PROPERTIES AUTOMOC ON AUTORCC ON)
target_include_directories(irt_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# oneTBB has members named emit: Qt must not define it (use Q_EMIT, Q_SIGNALS, Q_SLOTS).
target_compile_definitions(irt_ui PUBLIC QT_NO_KEYWORDS)
target_link_libraries(irt_ui
    PUBLIC irt_core Qt6::Core Qt6::Gui Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets
    PRIVATE irt_warnings)
