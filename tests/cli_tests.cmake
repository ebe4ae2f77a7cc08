# SPDX-License-Identifier: MIT
# Command-line behaviour: help, flag errors, scene errors, and a render of every bundled
# scene. Each case runs `irt` through tests/cli/expect.cmake.
set(IRT_EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.cmake)
set(IRT_SCENES ${PROJECT_SOURCE_DIR}/scenes)
set(IRT_CLI_OUT ${CMAKE_CURRENT_BINARY_DIR}/cli-out)
file(MAKE_DIRECTORY ${IRT_CLI_OUT})

function(irt_cli_test name code regex)
    cmake_parse_arguments(
        T "" "KEEP;ABSENT;WROTE;STATS;BUILT;MIN_PIXELS;INTERRUPT;INTERRUPTED_STATS;VERIFIED_STATS;FORBID"
        "" ${ARGN})
    set(cmd $<TARGET_FILE:irt> ${T_UNPARSED_ARGUMENTS})
    list(JOIN cmd "|" cmd_joined)
    add_test(NAME cli.${name}
             COMMAND ${CMAKE_COMMAND} "-DCMD=${cmd_joined}" -DCODE=${code} "-DREGEX=${regex}"
                     -DKEEP=${T_KEEP} -DABSENT=${T_ABSENT} -DWROTE=${T_WROTE}
                     -DSTATS=${T_STATS} -DBUILT=${T_BUILT}
                     -DMIN_PIXELS=${T_MIN_PIXELS} -DINTERRUPT=${T_INTERRUPT}
                     -DINTERRUPTED_STATS=${T_INTERRUPTED_STATS}
                     -DVERIFIED_STATS=${T_VERIFIED_STATS} "-DFORBID=${T_FORBID}"
                     -P ${IRT_EXPECT})
    set_tests_properties(cli.${name} PROPERTIES LABELS cli TIMEOUT 300)
endfunction()

irt_cli_test(help 0 "render" --help)
irt_cli_test(render_help 0 "--view" render --help)
irt_cli_test(validate_help 0 "SCENE" validate --help)
irt_cli_test(version 0 "irt 0.1.0" --version)
irt_cli_test(no_command 2 "subcommand")
irt_cli_test(unknown_command 2 "unknown command 'frobnicate' \\(commands: render, walk, replay, validate\\)"
             frobnicate ${IRT_SCENES}/sphere.json)
irt_cli_test(unknown_flag 2 "--frobnicate" render ${IRT_SCENES}/sphere.json --frobnicate)
irt_cli_test(bad_size 2 "--size: expected WxH" render ${IRT_SCENES}/sphere.json --size 12by9
             --out ${IRT_CLI_OUT}/bad_size.png KEEP ${IRT_CLI_OUT}/bad_size.png)
irt_cli_test(zero_size 2 "--size" render ${IRT_SCENES}/sphere.json --size 0x10)
# Checked while parsing, like every other flag: the message ends with the usage hint.
irt_cli_test(bad_size_says_usage 2 "--size: expected WxH .*got '12'.*for usage" render
             ${IRT_SCENES}/sphere.json --size 12)
irt_cli_test(bad_threads 2 "--threads: expected a whole number from 1 to 256, got '0'" render ${IRT_SCENES}/sphere.json --threads 0)
irt_cli_test(too_many_threads 2 "--threads" render ${IRT_SCENES}/sphere.json --threads 257)
# Numbers are decimal, as in a scene file: no 0x prefix, no hex float, nothing after.
irt_cli_test(hex_threads 2 "--threads: expected a whole number from 1 to 256, got '0x2'" render
             ${IRT_SCENES}/sphere.json --threads 0x2)
irt_cli_test(hex_epsilon 2 "--epsilon: expected a number, got '0x1p-3'" render
             ${IRT_SCENES}/sphere.json --mode interp --epsilon 0x1p-3)
# Checked as decimal, used as decimal: CLI11 itself reads a leading 0 as octal (0010 as 8).
irt_cli_test(leading_zero_is_decimal 0 "walk: 10 frames" walk ${IRT_SCENES}/occluder_walk.json
             --mode base --frames 0010 --size 8x6)
irt_cli_test(number_beyond_a_double 2 "--epsilon: expected a number from 0.001 to 10, got '1e400'"
             render ${IRT_SCENES}/sphere.json --mode interp --epsilon 1e400)
irt_cli_test(number_with_a_tail 2 "--min-pixels: expected a number, got '12px'" render
             ${IRT_SCENES}/sphere.json --mode interp --min-pixels 12px)
# More threads than cores run as asked: oneTBB capped them at the cores, with a warning.
irt_cli_test(threads_beyond_cores 0 "" render ${IRT_SCENES}/sphere.json --size 32x24 --threads 64
             --mode interp --out ${IRT_CLI_OUT}/threads_beyond_cores.png FORBID "TBB")
irt_cli_test(bad_mode 2 "--mode" render ${IRT_SCENES}/sphere.json --mode fancy)
irt_cli_test(bad_out_type 2 "unsupported image type" render ${IRT_SCENES}/sphere.json
             --out ${IRT_CLI_OUT}/x.tiff)
irt_cli_test(bad_view 2 "no view 'nope'" render ${IRT_SCENES}/museum.json --view nope)
irt_cli_test(missing_scene 2 "does-not-exist.json" render ${IRT_CLI_OUT}/does-not-exist.json)
# Where a command will write is checked before it renders: exit 2, nothing written.
irt_cli_test(out_folder_missing 2 "--out: folder '[^']*no/such' does not exist" render
             ${IRT_SCENES}/sphere.json --size 8x8 --out ${IRT_CLI_OUT}/no/such/folder.png)
irt_cli_test(stats_folder_missing 2 "--stats: folder '[^']*no/such' does not exist" render
             ${IRT_SCENES}/sphere.json --size 8x8 --out ${IRT_CLI_OUT}/stats_folder_missing.png
             --stats ${IRT_CLI_OUT}/no/such/stats.json ABSENT
             ${IRT_CLI_OUT}/stats_folder_missing.png)
irt_cli_test(stats_is_folder 2 "--stats: '[^']*cli-out' is a folder, not a file" render
             ${IRT_SCENES}/sphere.json --size 8x8 --out ${IRT_CLI_OUT}/stats_is_folder.png
             --stats ${IRT_CLI_OUT} ABSENT ${IRT_CLI_OUT}/stats_is_folder.png)
# A flag given where a file belongs is refused, not written as a file named "-q".
irt_cli_test(stats_looks_like_a_flag 2
             "--stats: '-q' looks like a flag, not a file; for a file of that name, write \\./-q"
             render ${IRT_SCENES}/sphere.json --size 8x8 --out ${IRT_CLI_OUT}/stats_flag.png
             --stats -q ABSENT ${CMAKE_CURRENT_BINARY_DIR}/-q)
irt_cli_test(out_dir_looks_like_a_flag 2 "--out-dir: '--verify' looks like a flag" walk
             ${IRT_SCENES}/occluder_walk.json --size 8x8 --frames 2 --out-dir --verify)
# An output that names an input or another output is refused before anything is read or
# written (a --stats naming the scene overwrote the scene).
irt_cli_test(stats_is_the_scene 2 "--stats: '[^']*stats-scene.json' is the input file" render
             ${IRT_CLI_OUT}/stats-scene.json --size 8x8 --out ${IRT_CLI_OUT}/stats-scene.png
             --stats ${IRT_CLI_OUT}/stats-scene.json KEEP ${IRT_CLI_OUT}/stats-scene.json)
# A texture the scene reads is an input too (the test works on a copy of the scene).
file(COPY ${IRT_SCENES}/textures.json ${IRT_SCENES}/textures DESTINATION ${IRT_CLI_OUT}/texture_guard)
irt_cli_test(out_is_a_texture 2 "--out: '[^']*wood.png' is the input file '[^']*wood.png'" render
             ${IRT_CLI_OUT}/texture_guard/textures.json --size 8x8
             --out ${IRT_CLI_OUT}/texture_guard/textures/wood.png
             KEEP ${IRT_CLI_OUT}/texture_guard/textures/wood.png)
irt_cli_test(out_is_stats 2 "--out and --stats name the same file" render
             ${IRT_SCENES}/sphere.json --size 8x8 --out ${IRT_CLI_OUT}/out-is-stats.png
             --stats ${IRT_CLI_OUT}/../cli-out/out-is-stats.png
             KEEP ${IRT_CLI_OUT}/out-is-stats.png)
irt_cli_test(debug_view_is_stats 2 "--stats and --debug-view paths name the same file" render
             ${IRT_SCENES}/sphere.json --size 8x8 --mode interp --out ${IRT_CLI_OUT}/dv.png
             --debug-view paths --stats ${IRT_CLI_OUT}/dv.paths.png ABSENT ${IRT_CLI_OUT}/dv.png)
# A --stats that is one of the frames --out-dir receives, and an output name longer than
# the folder takes, are refused before anything renders (else the render's work was lost,
# or a frame replaced, with status 0).
file(MAKE_DIRECTORY ${IRT_CLI_OUT}/stats_frames)
irt_cli_test(walk_stats_is_a_frame 2 "--stats: '[^']*frame-0002.paths.png' is one of the frames"
             walk ${IRT_SCENES}/occluder_walk.json --size 8x8 --frames 2 --mode interp
             --out-dir ${IRT_CLI_OUT}/stats_frames --debug-view paths
             --stats ${IRT_CLI_OUT}/stats_frames/frame-0002.paths.png
             KEEP ${IRT_CLI_OUT}/stats_frames/frame-0002.paths.png)
irt_cli_test(replay_stats_is_a_frame 2 "--stats: '[^']*frame_001.png' is one of the frames"
             replay ${IRT_SCENES}/edit_stale.json
             ${CMAKE_CURRENT_SOURCE_DIR}/data/edits/moved_caster.json --size 8x8
             --out-dir ${IRT_CLI_OUT}/stats_frames
             --stats ${IRT_CLI_OUT}/stats_frames/frame_001.png
             KEEP ${IRT_CLI_OUT}/stats_frames/frame_001.png)
# A frame that --out-dir would write over the scene, the edit script or a texture is refused
# before anything renders (the fuzzing found walk and replay overwriting all three).
set(IRT_INPUTS_DIR ${IRT_CLI_OUT}/out_dir_inputs)
file(MAKE_DIRECTORY ${IRT_INPUTS_DIR})
file(COPY_FILE ${CMAKE_CURRENT_SOURCE_DIR}/data/good_scenes/textures/wood.png
     ${IRT_INPUTS_DIR}/frame-0001.png)
file(WRITE ${IRT_INPUTS_DIR}/scene.json [=[{"format": "irt-scene", "version": 1,
  "camera": {"eye": [0, 1, 4], "target": [0, 0, 0], "fov_y_deg": 45},
  "textures": {"wood": {"file": "frame-0001.png"}},
  "materials": {"m": {"texture": "wood"}},
  "lights": [{"name": "l", "type": "point", "position": [1, 3, 2], "color": [1, 1, 1]}],
  "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}],
  "paths": [{"name": "p", "keyframes": [{"frame": 0, "eye": [0, 1, 4], "target": [0, 0, 0]},
                                        {"frame": 1, "eye": [0, 1, 5], "target": [0, 0, 0]}]}]}
]=])
file(WRITE ${IRT_INPUTS_DIR}/frame_001.png [=[{"steps": [{"camera": {"eye": [0, 1, 5], "target": [0, 0, 0]}}]}
]=])
irt_cli_test(walk_out_dir_holds_a_texture 2
             "--out-dir: '[^']*frame-0001.png' is the input file '[^']*frame-0001.png'"
             walk ${IRT_INPUTS_DIR}/scene.json --frames 2 --size 8x8 --out-dir ${IRT_INPUTS_DIR})
irt_cli_test(replay_out_dir_holds_the_script 2
             "--out-dir: '[^']*frame_001.png' is the input file '[^']*frame_001.png'"
             replay ${IRT_INPUTS_DIR}/scene.json ${IRT_INPUTS_DIR}/frame_001.png --size 8x8
             --out-dir ${IRT_INPUTS_DIR})
# A texture that only a later step of the script reads is an input too.
set(IRT_STEP_TEXTURE_DIR ${IRT_CLI_OUT}/out_dir_step_texture)
file(MAKE_DIRECTORY ${IRT_STEP_TEXTURE_DIR})
file(COPY_FILE ${IRT_INPUTS_DIR}/scene.json ${IRT_STEP_TEXTURE_DIR}/scene.json)
file(COPY_FILE ${CMAKE_CURRENT_SOURCE_DIR}/data/good_scenes/textures/wood.png
     ${IRT_STEP_TEXTURE_DIR}/frame-0001.png)
file(COPY_FILE ${CMAKE_CURRENT_SOURCE_DIR}/data/good_scenes/textures/wood.png
     ${IRT_STEP_TEXTURE_DIR}/frame_002.png)
file(WRITE ${IRT_STEP_TEXTURE_DIR}/retexture.json [=[{"steps": [
  {"camera": {"eye": [0, 1, 5], "target": [0, 0, 0]}},
  {"patch": [{"op": "replace", "path": "/textures/wood/file", "value": "frame_002.png"}]}]}
]=])
irt_cli_test(replay_out_dir_holds_a_later_texture 2
             "--out-dir: '[^']*frame_002.png' is the input file '[^']*frame_002.png'"
             replay ${IRT_STEP_TEXTURE_DIR}/scene.json ${IRT_STEP_TEXTURE_DIR}/retexture.json
             --size 8x8 --out-dir ${IRT_STEP_TEXTURE_DIR})
# --stats may not name a texture either, one the scene reads or one a later step reads.
irt_cli_test(walk_stats_is_a_texture 2
             "--stats: '[^']*frame-0001.png' is the input file '[^']*frame-0001.png'"
             walk ${IRT_INPUTS_DIR}/scene.json --frames 2 --size 8x8
             --stats ${IRT_INPUTS_DIR}/frame-0001.png)
irt_cli_test(replay_stats_is_a_later_texture 2
             "--stats: '[^']*frame_002.png' is the input file '[^']*frame_002.png'"
             replay ${IRT_STEP_TEXTURE_DIR}/scene.json ${IRT_STEP_TEXTURE_DIR}/retexture.json
             --size 8x8 --stats ${IRT_STEP_TEXTURE_DIR}/frame_002.png)
# A name that is no frame (frame-9.png, a frame beyond the walk's) may be the stats.
irt_cli_test(walk_stats_beside_frames 0 "" walk ${IRT_SCENES}/occluder_walk.json --size 8x8
             --frames 2 --out-dir ${IRT_CLI_OUT}/stats_frames
             --stats ${IRT_CLI_OUT}/stats_frames/frame-0003.png)
string(REPEAT "a" 300 long_name)
irt_cli_test(stats_name_too_long 2 "--stats: the file name '[a]+…' is 305 bytes long" render
             ${IRT_SCENES}/sphere.json --size 8x8 --out ${IRT_CLI_OUT}/long_stats_name.png
             --stats ${IRT_CLI_OUT}/${long_name}.json KEEP ${IRT_CLI_OUT}/long_stats_name.png)

# An --out that is a symbolic link is written through: the file it names is made, and the
# link stays. A link loop is refused before anything renders.
file(MAKE_DIRECTORY ${IRT_CLI_OUT}/link_target)
file(CREATE_LINK link_target/through.png ${IRT_CLI_OUT}/through_link.png SYMBOLIC)
irt_cli_test(out_through_a_link 0 "wrote [^ ]*through_link.png" render ${IRT_SCENES}/sphere.json
             --size 8x8 --out ${IRT_CLI_OUT}/through_link.png
             WROTE ${IRT_CLI_OUT}/link_target/through.png)
file(CREATE_LINK out_loop.png ${IRT_CLI_OUT}/out_loop.png SYMBOLIC)
irt_cli_test(out_link_loop 2 "--out: [^ ]*out_loop.png: cannot write: too many levels of symbolic"
             render ${IRT_SCENES}/sphere.json --size 8x8 --out ${IRT_CLI_OUT}/out_loop.png)

# A frame's place in --out-dir that holds a folder is refused before any frame renders.
file(MAKE_DIRECTORY ${IRT_CLI_OUT}/frame_in_the_way/frame-0002.png)
irt_cli_test(walk_frame_is_a_folder 2 "--out-dir: '[^']*frame-0002.png' is a folder" walk
             ${IRT_SCENES}/occluder_walk.json --size 8x8 --frames 2
             --out-dir ${IRT_CLI_OUT}/frame_in_the_way
             ABSENT ${IRT_CLI_OUT}/frame_in_the_way/frame-0001.png)
# The statistics cannot be written (a 1 KiB file size limit, as a full disk would stop
# them): the image was rendered and could be, but the old one stays, since every output is
# committed only once all are written.
add_test(NAME cli.failed_stats_write_keeps_the_old_image
         COMMAND ${CMAKE_COMMAND}
             "-DCMD=bash|-c|trap '' XFSZ && ulimit -f 1 && exec \"$0\" \"$@\"|$<TARGET_FILE:irt>|render|${IRT_SCENES}/sphere.json|--size|8x8|--mode|interp|--out|${IRT_CLI_OUT}/failed_stats.png|--stats|${IRT_CLI_OUT}/failed_stats.json"
             -DCODE=1 "-DREGEX=failed_stats.json: cannot write: File too large"
             -DKEEP=${IRT_CLI_OUT}/failed_stats.png -DABSENT=${IRT_CLI_OUT}/failed_stats.json
             -P ${IRT_EXPECT})
set_tests_properties(cli.failed_stats_write_keeps_the_old_image PROPERTIES LABELS cli TIMEOUT 300)

# A pipe or device is never renamed over (it would become a regular file), and every output
# is checked before any is written: a debug view that cannot be written keeps the others.
if(NOT EXISTS ${IRT_CLI_OUT}/stats.fifo)
    execute_process(COMMAND mkfifo ${IRT_CLI_OUT}/stats.fifo)
endif()
irt_cli_test(stats_is_a_pipe 2 "--stats: '[^']*stats.fifo' is not a regular file" render
             ${IRT_SCENES}/sphere.json --size 8x8 --out ${IRT_CLI_OUT}/stats_is_a_pipe.png
             --stats ${IRT_CLI_OUT}/stats.fifo KEEP ${IRT_CLI_OUT}/stats_is_a_pipe.png)
# A debug view's name, made from --out's, that is the scene file itself: refused before
# anything is written (it overwrote the scene with a PNG).
file(COPY_FILE ${IRT_SCENES}/sphere.json ${IRT_CLI_OUT}/scene_as_view.paths.png)
irt_cli_test(debug_view_is_the_scene 2 "--debug-view paths: '[^']*scene_as_view.paths.png' is the input file"
             render ${IRT_CLI_OUT}/scene_as_view.paths.png --mode interp --size 16x12
             --out ${IRT_CLI_OUT}/scene_as_view.png --debug-view paths
             ABSENT ${IRT_CLI_OUT}/scene_as_view.png)
file(MAKE_DIRECTORY ${IRT_CLI_OUT}/debug_view_folder.error.png)
irt_cli_test(debug_view_is_folder 2 "--debug-view error: '[^']*debug_view_folder.error.png' is a folder"
             render ${IRT_SCENES}/sphere.json --size 8x8 --mode interp
             --out ${IRT_CLI_OUT}/debug_view_folder.png --debug-view paths --debug-view error
             KEEP ${IRT_CLI_OUT}/debug_view_folder.paths.png)

# Every bad scene of the corpus: exit 2, the file named, the old output left alone.
file(GLOB IRT_BAD_SCENES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_scenes/*.json)
# too_deep_objects is bad only under the reduced depth limit its unit test loads it with.
list(FILTER IRT_BAD_SCENES EXCLUDE REGEX "too_deep_objects")
foreach(scene ${IRT_BAD_SCENES})
    get_filename_component(stem ${scene} NAME_WE)
    irt_cli_test(bad_scene.${stem} 2 "${stem}.json" render ${scene} --out
                 ${IRT_CLI_OUT}/bad-${stem}.png KEEP ${IRT_CLI_OUT}/bad-${stem}.png)
endforeach()

# Every bundled scene validates and renders (small), with stats.
file(GLOB IRT_GOOD_SCENES CONFIGURE_DEPENDS ${IRT_SCENES}/*.json)
foreach(scene ${IRT_GOOD_SCENES})
    get_filename_component(stem ${scene} NAME_WE)
    irt_cli_test(validate.${stem} 0 "valid irt scene" validate ${scene})
    irt_cli_test(render.${stem} 0 "wrote" render ${scene} --size 64x48 --out
                 ${IRT_CLI_OUT}/${stem}.exr --stats ${IRT_CLI_OUT}/${stem}.json
                 STATS ${IRT_CLI_OUT}/${stem}.json)
endforeach()

# A scene that loads but cannot be built: validate and render both name the file and the
# object, exit 2, and render writes nothing.
set(IRT_UNBUILDABLE ${CMAKE_CURRENT_SOURCE_DIR}/data/unbuildable/sphere_beyond_1e15.json)
irt_cli_test(validate.unbuildable 2 "sphere_beyond_1e15.json: objects\\[0\\]: .*beyond the 1e15"
             validate ${IRT_UNBUILDABLE})
irt_cli_test(render.unbuildable 2 "sphere_beyond_1e15.json: objects\\[0\\]: .*beyond the 1e15"
             render ${IRT_UNBUILDABLE} --mode interp --out ${IRT_CLI_OUT}/unbuildable.png
             ABSENT ${IRT_CLI_OUT}/unbuildable.png)

# Image regression, scene × view, against tests/data/reference (see update.sh there).
find_program(IRT_IDIFF idiff REQUIRED)
file(GLOB IRT_REFERENCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/reference/*.png)
foreach(ref ${IRT_REFERENCES})
    get_filename_component(name ${ref} NAME_WLE)  # scene.view
    string(REPLACE "." ";" parts ${name})
    list(GET parts 0 scene)
    list(GET parts 1 view)
    add_test(NAME image.${scene}.${view}
             COMMAND ${CMAKE_COMMAND} -DIRT=$<TARGET_FILE:irt> -DIDIFF=${IRT_IDIFF}
                     -DSCENE=${IRT_SCENES}/${scene}.json -DVIEW=${view} -DREF=${ref}
                     -DOUT=${IRT_CLI_OUT}/image-${name}.png -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/image_regression.cmake)
    set_tests_properties(image.${scene}.${view} PROPERTIES LABELS image TIMEOUT 300)
endforeach()

# The error bound (SPEC 9): every bundled scene, at four ε, interpolated and verified
# against base at a reduced size; any violation exits 3 and fails the case. The cases at
# reduced sizes take the paper's cost-model threshold (--min-pixels 12): the default, set
# for full-size frames, would build few interpolants in a 128x96 image.
foreach(scene ${IRT_GOOD_SCENES})
    get_filename_component(stem ${scene} NAME_WE)
    foreach(eps 0.05 0.1 0.2 0.5)
        irt_cli_test(interp.${stem}.eps${eps} 0 "verify: 0 violations" render ${scene} --mode interp
                     --epsilon ${eps} --verify --size 128x96 --min-pixels 12
                     --out ${IRT_CLI_OUT}/interp-${stem}-${eps}.png
                     --stats ${IRT_CLI_OUT}/interp-${stem}-${eps}.json)
    endforeach()
endforeach()
irt_cli_test(interp_needs_mode 2 "--verify needs --mode interp" render ${IRT_SCENES}/sphere.json --verify)
# Base would ignore them, and the user would not know: each is named.
irt_cli_test(base_refuses_interp_flags 2
             "--epsilon and --min-pixels need --mode interp .--mode base would ignore them"
             render ${IRT_SCENES}/sphere.json --epsilon 0.2 --min-pixels 10
             --out ${IRT_CLI_OUT}/base-refuses-interp-flags.png
             ABSENT ${IRT_CLI_OUT}/base-refuses-interp-flags.png)
irt_cli_test(bad_epsilon 2 "--epsilon: expected a number from 0.001 to 10, got '-1'" render ${IRT_SCENES}/sphere.json --mode interp --epsilon -1)
irt_cli_test(bad_debug_view 2 "--debug-view" render ${IRT_SCENES}/sphere.json --mode interp
             --debug-view sideways)
# reprojection and spans show the fast path, which a frame rendered alone never takes.
irt_cli_test(render_walk_only_debug_view 2 "--debug-view" render ${IRT_SCENES}/sphere.json
             --mode interp --debug-view spans)
irt_cli_test(debug_views 0 "debug view 'bound'" render ${IRT_SCENES}/sphere.json --mode interp
             --size 64x48 --out ${IRT_CLI_OUT}/views.png --debug-view paths --debug-view error
             --debug-view bound)

# The committed museum is what its generator writes (scenes/gen/make_museum.py).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME scenes.museum_is_generated
         COMMAND ${Python3_EXECUTABLE} ${IRT_SCENES}/gen/make_museum.py --check
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(scenes.museum_is_generated PROPERTIES LABELS scenes TIMEOUT 120
                     PASS_REGULAR_EXPRESSION "up to date")

# The capped interp cache (SPEC 7): a tight --memory-limit still verifies with zero
# violations, and the stats report the cache's memory and the sweep.
irt_cli_test(interp_memory_limit 0 "verify: 0 violations" render ${IRT_SCENES}/museum.json
             --mode interp --verify --size 96x72 --memory-limit 0.05 --evict-age 1 --min-pixels 12
             --out ${IRT_CLI_OUT}/memory-limit.png --stats ${IRT_CLI_OUT}/memory-limit.json
             BUILT ${IRT_CLI_OUT}/memory-limit.json MIN_PIXELS 12
             VERIFIED_STATS ${IRT_CLI_OUT}/memory-limit.json)
irt_cli_test(bad_evict_age 2 "--evict-age" render ${IRT_SCENES}/sphere.json --mode interp
             --evict-age 0)
irt_cli_test(bad_min_pixels 2 "--min-pixels" walk ${IRT_SCENES}/sphere.json --min-pixels -1)
irt_cli_test(nan_min_pixels 2 "--min-pixels: expected a number, got 'nan'" walk ${IRT_SCENES}/sphere.json
             --min-pixels nan)
irt_cli_test(nan_epsilon 2 "--epsilon: expected a number, got 'nan'" render ${IRT_SCENES}/sphere.json
             --mode interp --epsilon nan)

# Walkthroughs (SPEC 5): camera paths with the fast path, every frame verified against base
# (exit 3 on any violation). Reduced versions of the 60-frame museum walk at 1200x900, and
# the occluder_walk path, where a box comes into view and hides floor the last frame showed.
# At these small sizes the walks take the paper's cost-model threshold (--min-pixels 12):
# the default, set for full-size frames, would build too few cells to reproject.
# Where no GL context exists the fast path is off (one warning) and the frames still verify.
set(IRT_WALK_FAST "([1-9][0-9]*\\.[0-9]% fast|fast path is off)")
irt_cli_test(walk_help 0 "--frames" walk --help)
foreach(eps 0.1 0.5)
    irt_cli_test(walk.museum.eps${eps} 0 "verify: 0 violations" walk ${IRT_SCENES}/museum.json
                 --frames 4 --size 160x120 --epsilon ${eps} --verify --min-pixels 12
                 --stats ${IRT_CLI_OUT}/walk-museum-${eps}.json
                 BUILT ${IRT_CLI_OUT}/walk-museum-${eps}.json MIN_PIXELS 12
                 VERIFIED_STATS ${IRT_CLI_OUT}/walk-museum-${eps}.json)
endforeach()
# The shipped default threshold (200), at a size where it still builds valid interpolants.
irt_cli_test(walk.museum.default_min_pixels 0 "verify: 0 violations" walk
             ${IRT_SCENES}/museum.json --frames 3 --size 320x240 --verify
             --stats ${IRT_CLI_OUT}/walk-museum-default.json
             BUILT ${IRT_CLI_OUT}/walk-museum-default.json MIN_PIXELS 200)
file(MAKE_DIRECTORY ${IRT_CLI_OUT}/walk-occluder)
irt_cli_test(walk.occluder 0 "frame 5/5: [0-9.]+ ms, ${IRT_WALK_FAST}.*verify: 0 violations"
             walk ${IRT_SCENES}/occluder_walk.json --path back --size 160x120 --verify --min-pixels 12
             --out-dir ${IRT_CLI_OUT}/walk-occluder --debug-view paths --debug-view reprojection
             --debug-view spans --stats ${IRT_CLI_OUT}/walk-occluder.json
             WROTE ${IRT_CLI_OUT}/walk-occluder/frame-0005.spans.png)
# A walk under a cap below its first frame's memory: every frame sweeps (to age 1), the
# fast path reprojects what the sweep kept, and every frame still verifies.
irt_cli_test(walk.memory_limit 0 "verify: 0 violations" walk ${IRT_SCENES}/museum.json
             --frames 8 --size 96x72 --memory-limit 0.5 --verify --min-pixels 12
             --stats ${IRT_CLI_OUT}/walk-memory-limit.json BUILT ${IRT_CLI_OUT}/walk-memory-limit.json)
irt_cli_test(walk.occluder_one_thread 0 "verify: 0 violations" walk
             ${IRT_SCENES}/occluder_walk.json --frames 3 --size 96x72 --threads 1 --verify
             --min-pixels 12)
irt_cli_test(walk.base 0 "walk: 2 frames" walk ${IRT_SCENES}/occluder_walk.json --mode base
             --frames 2 --size 64x48)
irt_cli_test(walk.no_fast_path 0 "fast path: off.*verify: 0 violations" walk
             ${IRT_SCENES}/occluder_walk.json --frames 2 --size 64x48 --verify --no-fast-path)
irt_cli_test(walk.no_gl 0 "warning: no OpenGL context.*verify: 0 violations" walk
             ${IRT_SCENES}/occluder_walk.json --frames 2 --size 64x48 --verify)
set_tests_properties(cli.walk.no_gl PROPERTIES ENVIRONMENT IRT_GL=none)
# A misspelt choice is named, not taken for "none" with a reason that hides it.
irt_cli_test(walk.unknown_gl 0 "warning: no OpenGL context.*IRT_GL is 'eg1'; expected egl, osmesa or none" walk
             ${IRT_SCENES}/occluder_walk.json --frames 2 --size 32x24)
set_tests_properties(cli.walk.unknown_gl PROPERTIES ENVIRONMENT IRT_GL=eg1)
irt_cli_test(walk.bad_path 2 "no path 'nope'" walk ${IRT_SCENES}/occluder_walk.json --path nope)
irt_cli_test(walk.no_paths 2 "sphere.json: the scene has no camera paths" walk ${IRT_SCENES}/sphere.json)
# Eyes 10^5 and 10^7 away (narrow fields of view): the cones were hit up to 4·10^-5 off
# their surface and base shadowed them by themselves (62× and 309× over ε at these sizes).
set(IRT_FAR_EYE ${CMAKE_CURRENT_SOURCE_DIR}/data/far_eye)
irt_cli_test(render.far_eye_shadows 0 "verify: 0 violations" render
             ${IRT_FAR_EYE}/shadows_from_1e5.json --mode interp --verify --size 320x240
             --epsilon 0.1 --min-pixels 4 --out ${IRT_CLI_OUT}/far_eye_shadows.png)
irt_cli_test(render.far_eye_transformed 0 "verify: 0 violations" render
             ${IRT_FAR_EYE}/transformed_from_1e7.json --mode interp --verify --size 320x240
             --epsilon 0.1 --min-pixels 4 --out ${IRT_CLI_OUT}/far_eye_transformed.png)
# A lone object too small for its coordinates (its box rounds to a point at 1e14) still gets
# linetrees: their face pairs are at least 2^-40 of its magnitude thick (interp exited 1).
irt_cli_test(render.tiny_sphere_at_1e14 0 "verify: 0 violations" render
             ${IRT_FAR_EYE}/tiny_sphere_at_1e14.json --mode interp --verify --size 32x24
             --out ${IRT_CLI_OUT}/tiny_sphere_at_1e14.png)
# A path whose eye passes over the target (the middle frame looks along up) renders; one
# whose eye passes through its target between keyframes is refused when the scene loads,
# whichever frames a walk would render.
set(IRT_PATHS ${CMAKE_CURRENT_SOURCE_DIR}/data/paths)
irt_cli_test(walk.path_over_the_target 0 "frame 3/3.*verify: 0 violations" walk
             ${IRT_PATHS}/over_the_target.json --path over --size 32x24 --verify)
irt_cli_test(walk.path_eye_meets_target 2
             "eye_meets_target.json:[0-9]+:[0-9]+: paths\\[0\\].keyframes\\[1\\].eye: expected the eye to stay off the target since the previous keyframe, but it passes through it at frame 1"
             walk ${IRT_PATHS}/eye_meets_target.json --path swap --frames 2 --size 32x24
             --stats ${IRT_CLI_OUT}/walk-eye-meets-target.json
             ABSENT ${IRT_CLI_OUT}/walk-eye-meets-target.json)
irt_cli_test(walk.verify_needs_interp 2 "--verify needs --mode interp" walk
             ${IRT_SCENES}/occluder_walk.json --mode base --verify)
irt_cli_test(walk.base_refuses_cache_flags 2 "--memory-limit and --evict-age need --mode interp"
             walk ${IRT_SCENES}/occluder_walk.json --mode base --memory-limit 4 --evict-age 3)
irt_cli_test(walk.views_need_out_dir 2 "needs --out-dir" walk ${IRT_SCENES}/occluder_walk.json
             --debug-view spans)
irt_cli_test(walk.out_dir_missing 2 "--out-dir: folder '[^']*no-such-folder' does not exist"
             walk ${IRT_SCENES}/occluder_walk.json --frames 2 --size 16x12
             --out-dir ${IRT_CLI_OUT}/no-such-folder)
irt_cli_test(walk.out_dir_is_file 2 "--out-dir: '[^']*occluder_walk.json' is not a folder" walk
             ${IRT_SCENES}/occluder_walk.json --frames 2 --size 16x12
             --out-dir ${IRT_SCENES}/occluder_walk.json)
# Ctrl+C (SIGINT after INTERRUPT seconds): a walk keeps its finished frames and their
# stats, a render writes nothing; both exit 130.
irt_cli_test(walk.interrupted 130 "walk: interrupted after [0-9]+ of 100000 frames" walk
             ${IRT_SCENES}/occluder_walk.json --frames 100000 --size 64x48 --verify --quiet
             --stats ${IRT_CLI_OUT}/walk-interrupted.json INTERRUPT 3
             INTERRUPTED_STATS ${IRT_CLI_OUT}/walk-interrupted.json)
# One thread: 12 Mpx of the museum take seconds whatever the core count (about 7 here), so
# the signal comes well after the handler is in place even on a loaded machine.
irt_cli_test(render.interrupted 130 "interrupted; nothing written" render
             ${IRT_SCENES}/museum.json --size 4000x3000 --threads 1 --quiet
             --out ${IRT_CLI_OUT}/render-interrupted.png INTERRUPT 2
             KEEP ${IRT_CLI_OUT}/render-interrupted.png)
# Glass in glass around the eye at max_depth 40 (2^41 rays a pixel): the tracer polls the
# cancel token deep in its trees, so Ctrl+C ends the render, base or interp, within a tile.
# The signal comes 3 s in, well after the handler is in place on a loaded machine (at 1 s a
# loaded CI machine was still starting irt, and the default action ended it silently).
foreach(mode base interp)
    irt_cli_test(render.interrupted_endless_trees_${mode} 130 "interrupted; nothing written"
                 render ${CMAKE_CURRENT_SOURCE_DIR}/data/good_scenes/nested_glass_deep.json
                 --mode ${mode} --quiet --out ${IRT_CLI_OUT}/render-endless-${mode}.png
                 INTERRUPT 3 ABSENT ${IRT_CLI_OUT}/render-endless-${mode}.png)
endforeach()
# Ctrl+C during a validation ends it: it must not go on to call the scene valid. A scene
# of a million spheres (61 MB, under the loader's 64 MiB; written here once, by rename so
# that an interrupted configure leaves no part of it) takes about 6 s to load and build
# here, so the signal at 1 s comes during that on a machine up to six times as fast.
set(IRT_MANY_SPHERES ${IRT_CLI_OUT}/many-spheres.json)
if(NOT EXISTS ${IRT_MANY_SPHERES})
    string(REPEAT "{\"type\":\"sphere\",\"material\":\"m\",\"center\":[0,0,0],\"radius\":1},"
           999999 spheres)
    file(WRITE ${IRT_MANY_SPHERES}.part
         "{\"format\":\"irt-scene\",\"version\":1,\"camera\":{\"eye\":[0,0,4],\"target\":[0,0,0],"
         "\"up\":[0,1,0],\"fov_y_deg\":40},\"materials\":{\"m\":{\"diffuse\":[0.5,0.5,0.5]}},"
         "\"lights\":[],\"objects\":[${spheres}"
         "{\"type\":\"sphere\",\"material\":\"m\",\"center\":[0,0,0],\"radius\":1}]}")
    file(RENAME ${IRT_MANY_SPHERES}.part ${IRT_MANY_SPHERES})
endif()
irt_cli_test(validate.interrupted 130 "" validate ${IRT_MANY_SPHERES} INTERRUPT 1
             FORBID "valid irt scene")
file(MAKE_DIRECTORY ${IRT_CLI_OUT}/walk-stats-missing)
irt_cli_test(walk.stats_folder_missing 2 "--stats: folder '[^']*no/such' does not exist" walk
             ${IRT_SCENES}/occluder_walk.json --frames 2 --size 16x12
             --out-dir ${IRT_CLI_OUT}/walk-stats-missing --stats ${IRT_CLI_OUT}/no/such/s.json
             ABSENT ${IRT_CLI_OUT}/walk-stats-missing/frame-0001.png)

# Edit scripts (SPEC 8): `irt replay` keeps one interpolant cache across the edits of a
# script (applyEdit after each) and verifies every frame against a fresh base render of the
# edited scene; any violation (stale radiance) exits 3. SCRIPT:SCENE pairs. The two retint
# scripts are the bound hunt's: a floor turned black kept its light parts' float rounding,
# which a light 10^5 times brighter took to 12× the bound; a retint in the step that
# removed every light read past the new scene's lights and crashed. A light added to a list
# that an earlier step emptied (canonical JSON leaves the empty list out) must apply.
set(IRT_EDITS ${CMAKE_CURRENT_SOURCE_DIR}/data/edits)
set(IRT_REPLAYS moved_caster:edit_stale delete_mirror:edit_stale
                light_behind_occluder:edit_stale every_kind_museum:museum csg_edits:csg
                texture_edits:textures settings_edits:textures depth_and_sky:glass
                retint_to_black:edit_stale retint_and_lights_gone:edit_stale
                lights_emptied_and_added:edit_stale)
file(MAKE_DIRECTORY ${IRT_CLI_OUT}/replay)
irt_cli_test(replay_help 0 "EDITS" replay --help)
foreach(pair ${IRT_REPLAYS})
    string(REPLACE ":" ";" pair ${pair})
    list(GET pair 0 script)
    list(GET pair 1 scene)
    foreach(eps 0.1 0.5)
        irt_cli_test(replay.${script}.eps${eps} 0 "verify: 0 violations" replay
                     ${IRT_SCENES}/${scene}.json ${IRT_EDITS}/${script}.json --mode interp --verify
                     --size 128x96 --epsilon ${eps} --min-pixels 12
                     --stats ${IRT_CLI_OUT}/replay/${script}-${eps}.json)
    endforeach()
endforeach()
# Objects that swap places in the list, their coplanar faces overlapping (the earlier one is
# seen): the pixel cache must not keep the faces that lost.
foreach(eps 0.1 0.5)
    irt_cli_test(replay.reorder_coplanar.eps${eps} 0 "verify: 0 violations" replay
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/good_scenes/coplanar_blocks.json
                 ${IRT_EDITS}/reorder_coplanar.json --mode interp --verify --size 96x72
                 --epsilon ${eps} --min-pixels 12)
endforeach()
# The pixel cache keeps a traced pixel's parts as floats (the bound hunt of 2026-12-18):
# a mirror pixel whose green falls from 1e13 while its red stays there kept the green's
# rounding (its size was checked on the largest channel only), and a highlight of 8e39 or
# a reflectance of 1e-46 became inf or 0 in a float, so an edit of the light's colour
# gave inf or nothing. Each must come out within the bound.
foreach(eps 0.001 0.1)
    irt_cli_test(replay.light_loses_channels.eps${eps} 0 "verify: 0 violations" replay
                 ${IRT_SCENES}/edit_stale.json ${IRT_EDITS}/light_loses_channels.json --verify
                 --size 160x120 --epsilon ${eps})
endforeach()
# A camera step is validated with the paths, whose keyframes without an up take the
# camera's: one that made keyframe 0 look along it was accepted, and the valid step after
# it refused for it.
irt_cli_test(replay.camera_up_along_a_keyframe 2
             "steps\\[0\\]\\.camera: step 1 \\(\"an up that.*paths\\[0\\]\\.keyframes\\[0\\]: the scene camera's up"
             replay ${IRT_SCENES}/csg.json ${IRT_EDITS}/camera_up_along_a_keyframe.json
             --size 16x12)
irt_cli_test(replay.hot_light_loses_channels 0 "verify: 0 violations" replay
             ${IRT_SCENES}/shadows.json ${IRT_EDITS}/hot_light_loses_channels.json --verify
             --epsilon 0.05)
irt_cli_test(replay.highlight_beyond_floats 0 "verify: 0 violations" replay
             ${CMAKE_CURRENT_SOURCE_DIR}/data/good_scenes/highlight_beyond_floats.json
             ${IRT_EDITS}/first_light_off.json --verify)
irt_cli_test(replay.reflectance_below_floats 0 "verify: 0 violations" replay
             ${CMAKE_CURRENT_SOURCE_DIR}/data/good_scenes/reflectance_below_floats.json
             ${IRT_EDITS}/first_light_1e15.json --verify)
# A step that sets settings.epsilon renders at that ε from then on (no interpolant kept),
# unless --epsilon holds it; --verify checks each frame against its own ε.
irt_cli_test(replay.epsilon_edits 0
             "step 1 [^[]*\\[epsilon\\].*step 2 [^[]*\\[light colour\\].*step 3 [^[]*\\[material, epsilon\\].*verify: 0 violations"
             replay ${IRT_SCENES}/sphere.json ${IRT_EDITS}/epsilon_edits.json --verify
             --size 96x72 --min-pixels 12 --stats ${IRT_CLI_OUT}/replay/epsilon_edits.json)
irt_cli_test(replay.epsilon_flag_holds 0 "step 1 [^[]*\\[none\\].*verify: 0 violations" replay
             ${IRT_SCENES}/sphere.json ${IRT_EDITS}/epsilon_edits.json --verify --size 96x72
             --min-pixels 12 --epsilon 0.1)
# At 128x96 the museum's cells mostly fail the cost model; 320x240 keeps interpolants
# across its edits, at the default threshold. And replay under a tight cache cap (eviction
# between edits).
irt_cli_test(replay.every_kind_museum.320x240 0 "verify: 0 violations" replay
             ${IRT_SCENES}/museum.json ${IRT_EDITS}/every_kind_museum.json --verify --size 320x240
             --epsilon 0.1 --stats ${IRT_CLI_OUT}/replay/every_kind_museum-320x240.json
             BUILT ${IRT_CLI_OUT}/replay/every_kind_museum-320x240.json MIN_PIXELS 200)
# The museum without the pixel cache and without re-weighting: every edit through the
# interpolants alone.
irt_cli_test(replay.every_kind_museum.no_pixel_cache 0 "verify: 0 violations" replay
             ${IRT_SCENES}/museum.json ${IRT_EDITS}/every_kind_museum.json --verify --size 320x240
             --epsilon 0.1 --no-pixel-cache --no-reweight)
irt_cli_test(replay.memory_limit 0 "verify: 0 violations" replay ${IRT_SCENES}/edit_stale.json
             ${IRT_EDITS}/light_behind_occluder.json --verify --size 160x120 --memory-limit 0.05
             --evict-age 1 --min-pixels 12 --stats ${IRT_CLI_OUT}/replay-memory-limit.json
             VERIFIED_STATS ${IRT_CLI_OUT}/replay-memory-limit.json)
irt_cli_test(replay.out_dir 0 "frame 6/6, step 6 .*verify: 0 violations" replay
             ${IRT_SCENES}/edit_stale.json ${IRT_EDITS}/moved_caster.json --verify --size 64x48
             --no-fast-path --threads 1 --min-pixels 12 --out-dir ${IRT_CLI_OUT}/replay
             WROTE ${IRT_CLI_OUT}/replay/frame_006.png)
irt_cli_test(replay.base 0 "replay: 5 steps, 6 frames" replay ${IRT_SCENES}/edit_stale.json
             ${IRT_EDITS}/delete_mirror.json --mode base --size 64x48)
file(MAKE_DIRECTORY ${IRT_CLI_OUT}/replay-stats-missing)
irt_cli_test(replay.stats_folder_missing 2 "--stats: folder '[^']*no/such' does not exist"
             replay ${IRT_SCENES}/edit_stale.json ${IRT_EDITS}/moved_caster.json --size 16x12
             --out-dir ${IRT_CLI_OUT}/replay-stats-missing --stats ${IRT_CLI_OUT}/no/such/s.json
             ABSENT ${IRT_CLI_OUT}/replay-stats-missing/frame_000.png)
irt_cli_test(replay.missing_script 2 "does-not-exist.json: cannot open edit script" replay
             ${IRT_SCENES}/edit_stale.json ${IRT_CLI_OUT}/does-not-exist.json)
irt_cli_test(replay.missing_scene 2 "does-not-exist.json" replay
             ${IRT_CLI_OUT}/does-not-exist.json ${IRT_EDITS}/moved_caster.json)
irt_cli_test(replay.bad_patch 2 "bad_patch.json:[0-9]+:[0-9]+: steps\\[1\\].patch: step 2 .*objects\\[9\\]"
             replay ${IRT_SCENES}/edit_stale.json ${IRT_EDITS}/bad/bad_patch.json
             --stats ${IRT_CLI_OUT}/replay-bad.json KEEP ${IRT_CLI_OUT}/replay-bad.json)
# The operation that fails is named, not the patch's first.
irt_cli_test(replay.bad_second_op 2
             "bad_second_op.json:[0-9]+:[0-9]+: steps\\[0\\].patch: step 1 .*lights\\[5\\]: the edit does not apply: operation 2 \\(\"remove\"\\)"
             replay ${IRT_SCENES}/edit_stale.json ${IRT_EDITS}/bad/bad_second_op.json)
irt_cli_test(replay.bad_camera 2 "bad_camera.json:[0-9]+:[0-9]+: steps\\[0\\].camera: step 1 .*target"
             replay ${IRT_SCENES}/edit_stale.json ${IRT_EDITS}/bad/bad_camera.json)
irt_cli_test(replay.bad_step 2 "bad_step.json:[0-9]+:[0-9]+: steps\\[0\\].camera.eye: expected a vec3"
             replay ${IRT_SCENES}/edit_stale.json ${IRT_EDITS}/bad/bad_step.json)
# A step that applies and validates but cannot be built (a texture that does not decode)
# is found before frame 0 is written.
file(MAKE_DIRECTORY ${IRT_CLI_OUT}/replay-bad-texture)
irt_cli_test(replay.bad_texture 2
             "bad_texture.json:[0-9]+:[0-9]+: steps\\[0\\]: step 1 .*cannot be built: .*textures.cut.file: .*truncated.png: cannot read image: [^\n]*; [^\n]*\\(texture 'cut'\\)"
             replay ${CMAKE_CURRENT_SOURCE_DIR}/data/good_scenes/full.json
             ${IRT_EDITS}/bad/bad_texture.json --mode base --size 16x12
             --out-dir ${IRT_CLI_OUT}/replay-bad-texture
             KEEP ${IRT_CLI_OUT}/replay-bad-texture/frame_000.png)
irt_cli_test(replay.bad_json 2 "bad_json.json:[0-9]+:[0-9]+: invalid JSON" replay
             ${IRT_SCENES}/edit_stale.json ${IRT_EDITS}/bad/bad_json.json)
irt_cli_test(replay.verify_needs_interp 2 "--verify needs --mode interp" replay
             ${IRT_SCENES}/edit_stale.json ${IRT_EDITS}/moved_caster.json --mode base --verify)
