# SPDX-License-Identifier: MIT
# Renders SCENE (VIEW, or its camera for "default") at 160x120 and compares it with REF
# using OpenImageIO's idiff: at most 0.02% of pixels may differ by more than 0.004.
#   cmake -DIRT=... -DIDIFF=... -DSCENE=... -DVIEW=... -DREF=... -DOUT=... -P image_regression.cmake
set(view_flag)
if(NOT VIEW STREQUAL "default")
    set(view_flag --view ${VIEW})
endif()
execute_process(COMMAND ${IRT} render ${SCENE} ${view_flag} --size 160x120 --out ${OUT} -q
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "render failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${IDIFF} -fail 0.004 -failpercent 0.02 -warn 0.002 ${REF} ${OUT}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
# idiff: 0 identical/ok, 1 warning, 2 failure, larger: error.
if(rc GREATER 1)
    message(FATAL_ERROR "${OUT} differs from ${REF} (idiff ${rc}):\n${out}${err}")
endif()
message(STATUS "matches ${REF}")
