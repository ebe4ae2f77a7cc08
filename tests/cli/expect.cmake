# SPDX-License-Identifier: MIT
# Runs one command and checks its exit status and output; optionally that a file kept its
# contents (bad input must leave existing files untouched).
# With BUILT, that an interp run built valid interpolants (at the cost-model threshold
# MIN_PIXELS, when given).
# With FORBID, that the output does not match that regular expression.
# With ABSENT, that the run left no file at that path (a command that fails on a flag must
# fail before it writes anything). With WROTE, that the run wrote a file at that path (removed
# before it runs), as the user guide names it.
# With VERIFIED_STATS, that the stats file's summary holds the verify totals of a clean run.
# With INTERRUPT, the command gets SIGINT (Ctrl+C) after that many seconds; with
# INTERRUPTED_STATS, that its stats file holds the frames it finished, says it was
# interrupted and (the run was verified) counts no violations in its summary.
#   cmake -DCMD="a|b|c" -DCODE=2 [-DREGEX=...] [-DFORBID=...] [-DKEEP=path] [-DABSENT=path] [-DWROTE=path]
#         [-DSTATS=file.json] [-DBUILT=stats.json [-DMIN_PIXELS=N]]
#         [-DVERIFIED_STATS=file.json]
#         [-DINTERRUPT=seconds [-DINTERRUPTED_STATS=file.json]] -P expect.cmake
if(KEEP)
    file(WRITE ${KEEP} "sentinel contents")
endif()
foreach(stale ${ABSENT} ${WROTE} ${INTERRUPTED_STATS} ${VERIFIED_STATS})
    file(REMOVE ${stale})
endforeach()
string(REPLACE "|" ";" CMD "${CMD}")
if(INTERRUPT)
    find_program(TIMEOUT timeout REQUIRED)
    # --foreground: the signal goes to irt alone, once (else timeout sends it to irt and
    # then to its process group, and the second one kills irt as meant).
    set(CMD ${TIMEOUT} --foreground -s INT --preserve-status ${INTERRUPT} ${CMD})
endif()
execute_process(COMMAND ${CMD} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
if(NOT rc STREQUAL CODE)
    message(FATAL_ERROR "expected exit status ${CODE}, got ${rc}\n--- output ---\n${all}")
endif()
if(REGEX AND NOT all MATCHES "${REGEX}")
    message(FATAL_ERROR "output does not match '${REGEX}'\n--- output ---\n${all}")
endif()
if(FORBID AND all MATCHES "${FORBID}")
    message(FATAL_ERROR "output matches '${FORBID}'\n--- output ---\n${all}")
endif()
if(KEEP)
    file(READ ${KEEP} kept)
    if(NOT kept STREQUAL "sentinel contents")
        message(FATAL_ERROR "${KEEP} was changed")
    endif()
endif()
if(WROTE AND NOT EXISTS ${WROTE})
    message(FATAL_ERROR "${WROTE} was not written\n--- output ---\n${all}")
endif()
if(ABSENT AND EXISTS ${ABSENT})
    message(FATAL_ERROR "${ABSENT} was written\n--- output ---\n${all}")
endif()
if(INTERRUPTED_STATS)
    file(READ ${INTERRUPTED_STATS} json)
    string(JSON done GET "${json}" interrupted frames_done)
    string(JSON asked GET "${json}" interrupted frames_asked)
    string(JSON n LENGTH "${json}" frames)
    if(NOT done EQUAL n OR NOT done LESS asked)
        message(FATAL_ERROR "${INTERRUPTED_STATS}: ${n} frames, ${done} done of ${asked} asked")
    endif()
    # The run was verified: its summary counts the finished frames' violations (none).
    string(JSON violations GET "${json}" summary violations)
    if(NOT violations EQUAL 0)
        message(FATAL_ERROR "${INTERRUPTED_STATS}: summary.violations is ${violations}")
    endif()
endif()
if(VERIFIED_STATS)
    # A verified run's summary sums its frames' verify keys: no violations, a largest
    # ratio below 1, and the base renders' time.
    file(READ ${VERIFIED_STATS} json)
    string(JSON violations GET "${json}" summary violations)
    string(JSON pixels GET "${json}" summary violating_pixels)
    string(JSON ratio GET "${json}" summary max_ratio)
    string(JSON baseMs GET "${json}" summary base_wall_ms_total)
    if(NOT violations EQUAL 0 OR NOT pixels EQUAL 0 OR NOT ratio LESS 1 OR NOT ratio GREATER 0
       OR NOT baseMs GREATER 0)
        message(FATAL_ERROR "${VERIFIED_STATS}: unexpected summary\n${json}")
    endif()
endif()
if(STATS)
    # The stats JSON has a frame with eye rays counted and a summary.
    file(READ ${STATS} json)
    string(JSON eye GET "${json}" frames 0 rays eye)
    string(JSON total GET "${json}" frames 0 pixels total)
    string(JSON frames GET "${json}" summary frames)
    if(NOT eye GREATER 0 OR NOT eye EQUAL total OR NOT frames EQUAL 1)
        message(FATAL_ERROR "${STATS}: unexpected statistics\n${json}")
    endif()
endif()
if(BUILT)
    # The last frame's totals count interpolants since the renderer was made.
    file(READ ${BUILT} json)
    string(JSON n LENGTH "${json}" frames)
    math(EXPR last "${n} - 1")
    string(JSON valid GET "${json}" frames ${last} interpolants valid)
    if(NOT valid GREATER 0)
        message(FATAL_ERROR "${BUILT}: no valid interpolant was built\n--- output ---\n${all}")
    endif()
    if(MIN_PIXELS)
        # walk and replay write it at the top level, render in its frame.
        string(JSON mp ERROR_VARIABLE missing GET "${json}" min_pixels)
        if(missing)
            string(JSON mp GET "${json}" frames 0 min_pixels)
        endif()
        if(NOT mp MATCHES "^${MIN_PIXELS}(\\.0*)?$")
            message(FATAL_ERROR "${BUILT}: min_pixels is ${mp}, not ${MIN_PIXELS}")
        endif()
    endif()
endif()
message(STATUS "ok: exit ${rc}")
