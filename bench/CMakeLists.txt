# SPDX-License-Identifier: MIT
add_executable(irt_bench_rays ray_throughput.cpp)
target_link_libraries(irt_bench_rays PRIVATE irt_core irt_warnings)

# The paper's Fig. 16 for scenes/plane.json: run as `irt_fig16 bench/fig16` from the root.
add_executable(irt_fig16 fig16/fig16.cpp)
target_link_libraries(irt_fig16 PRIVATE irt_core irt_warnings PkgConfig::OIIO)
