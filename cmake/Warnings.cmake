# SPDX-License-Identifier: MIT
# One INTERFACE target that carries the project's warning flags (after pbrt's pbrt_warnings).
add_library(irt_warnings INTERFACE)
target_compile_options(irt_warnings INTERFACE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual
    -Wno-unused-parameter $<$<BOOL:${IRT_WERROR}>:-Werror>)
