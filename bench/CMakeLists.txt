# SPDX-License-Identifier: MIT
add_executable(irt_bench_rays ray_throughput.cpp)
target_link_libraries(irt_bench_rays PRIVATE irt_core irt_warnings)

# The paper's Fig. 16 for scenes/plane.json: run as `irt_fig16 bench/fig16` from the root.
add_executable(irt_fig16 fig16/fig16.cpp)
target_link_libraries(irt_fig16 PRIVATE irt_core irt_warnings PkgConfig::OIIO)

# Studio edit latency: a material or light colour change to the updated viewport frames.
if(TARGET irt_ui)
    add_executable(irt_bench_studio_latency studio_latency.cpp)
    target_link_libraries(irt_bench_studio_latency PRIVATE irt_ui irt_warnings)
    # The GUI thread's whole share of an edit, every panel's refresh included.
    add_executable(irt_bench_studio_edit studio_edit_gui.cpp)
    target_link_libraries(irt_bench_studio_edit PRIVATE irt_ui irt_warnings)
    target_compile_definitions(irt_bench_studio_edit PRIVATE IRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    # A camera path played in the viewport (the Camera paths panel's Play), base and interp.
    add_executable(irt_bench_studio_playback studio_playback.cpp)
    target_link_libraries(irt_bench_studio_playback PRIVATE irt_ui irt_warnings)
endif()

# The walkthrough under a memory cap (SPEC 7, Fig. 25): driven by bench/memory_bench.py.
add_executable(irt_bench_memory memory_walk.cpp)
target_link_libraries(irt_bench_memory PRIVATE irt_core irt_warnings)

# Editing with precise invalidation (SPEC 8) on the museum, every kind of edit.
add_executable(irt_bench_edits edit_bench.cpp)
target_link_libraries(irt_bench_edits PRIVATE irt_core irt_warnings)
target_compile_definitions(irt_bench_edits PRIVATE IRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The GUI thread's share of a studio edit: SceneDocument::apply for a camera move and a
# material edit.
add_executable(irt_bench_document document_apply.cpp)
target_link_libraries(irt_bench_document PRIVATE irt_core irt_warnings)
target_compile_definitions(irt_bench_document PRIVATE IRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
