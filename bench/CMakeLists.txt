# SPDX-License-Identifier: MIT
add_executable(irt_bench_rays ray_throughput.cpp)
target_link_libraries(irt_bench_rays PRIVATE irt_core irt_warnings)
