# Tests that need VTK: real volumes from ../shared/data, file IO, the camera against vtkCamera,
# and the isokd tool itself (exit status, one-line errors, JSON output).
include(GoogleTest)
add_executable(IsoKDAppsTests TestCameraAgainstVtk.cxx TestRealData.cxx TestSafeFiles.cxx TestVolumeFile.cxx)
target_include_directories(IsoKDAppsTests PRIVATE ${PROJECT_SOURCE_DIR}/Core/Testing)
target_link_libraries(IsoKDAppsTests PRIVATE IsoKD::IO IsoKD::CoreKernels VTK::RenderingCore VTK::IOImage VTK::IOXML
  GTest::gtest_main)
target_compile_definitions(IsoKDAppsTests PRIVATE
  ISOKD_SHARED_DATA_DIR="${ISOKD_SHARED_DATA_DIR}" ISOKD_DATA_DIR="${PROJECT_SOURCE_DIR}/Data")
gtest_discover_tests(IsoKDAppsTests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS Apps)

# Command-line behaviour: each test runs isokd through RunIsokd.cmake, which checks the exit
# status, that errors are one line on stderr, and that the output holds the expected text
# (EXPECT: a regular expression; JSON_KEYS: keys of the JSON output; JSON_ZERO: dotted paths
# whose value must be 0; COPY: files copied into its folder first, which must stay unchanged;
# ENV: NAME=VALUE in isokd's environment).
function(isokd_cli_test name)
  cmake_parse_arguments(T "" "EXIT;EXPECT;JSON_KEYS;JSON_ZERO;ENV" "ARGS;COPY" ${ARGN})
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND}
    -DISOKD=$<TARGET_FILE:isokd> "-DARGS=${T_ARGS}" -DEXIT=${T_EXIT} "-DEXPECT=${T_EXPECT}"
    "-DJSON_KEYS=${T_JSON_KEYS}" "-DJSON_ZERO=${T_JSON_ZERO}" "-DCOPY=${T_COPY}" -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_${name}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/RunIsokd.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS Apps ENVIRONMENT "${T_ENV}")
endfunction()

set(ml ${PROJECT_SOURCE_DIR}/Data/marschner_lobb.vti)
isokd_cli_test(help EXIT 0 ARGS --help EXPECT "render.*stats.*verify.*generate.*pick")
isokd_cli_test(render_help EXIT 0 ARGS render --help
  EXPECT "--iso.*--method.*--accel.*--leaf.*--split.*--sah-cost.*--hybrid-ratio.*--sah-iso.*--grid-cell.*--threads.*--size.*--color.*--opacity.*--camera.*--parallel.*--repeat")
isokd_cli_test(stats_help EXIT 0 ARGS stats --help EXPECT "--repeat.*--json")
isokd_cli_test(verify_help EXIT 0 ARGS verify --help EXPECT "--rays.*--seed.*--json")
isokd_cli_test(render_default EXIT 0 ARGS render ${ml} --iso 0.5 --size 64x48 -o out.png --repeat 3
  EXPECT "64x48, exact \\+ kdtree.*frames 3: min")
isokd_cli_test(render_two_surfaces EXIT 0 ARGS render ${ml} --iso 0.3,0.6 --color 1,0,0 --color "#00ff00"
  --accel grid --method neubauer --parallel --size 40 -o out.png EXPECT "40x40, neubauer \\+ grid")
isokd_cli_test(render_translucent EXIT 0 ARGS render ${ml} --iso 0.3,0.6 --opacity 0.4 --size 40 -o out.png
  EXPECT "40x40, exact \\+ kdtree")
# Shadows and ambient occlusion: the occlusion rays are counted; bad values are one line.
isokd_cli_test(shadows_ao_json EXIT 0 ARGS stats ${ml} --iso 0.5 --size 48 --shadows --light 0.3,0.4,1 --light 0,0,-1
  --ao 4 --ao-radius 0.5 --json JSON_KEYS "occlusion_rays;occlusion_intersect_calls"
  EXPECT "\"occlusion_rays\": [1-9][0-9]*")
isokd_cli_test(shadows_render EXIT 0 ARGS render ${ml} --iso 0.5 --size 48 --shadows --ao 3 -o out.png
  EXPECT "48x48, exact \\+ kdtree, [1-9][0-9.]*% of pixels hit")
isokd_cli_test(ao_zero EXIT 1 ARGS render ${ml} --iso 0.5 --ao 0 -o out.png EXPECT "--ao")
isokd_cli_test(ao_too_many EXIT 1 ARGS render ${ml} --iso 0.5 --ao 257 -o out.png EXPECT "--ao")
isokd_cli_test(ao_radius_negative EXIT 1 ARGS render ${ml} --iso 0.5 --ao 2 --ao-radius -1 -o out.png
  EXPECT "--ao-radius")
isokd_cli_test(light_zero EXIT 1 ARGS render ${ml} --iso 0.5 --shadows --light 0,0,0 -o out.png
  EXPECT "light '0,0,0' is not a direction")
isokd_cli_test(light_not_numbers EXIT 1 ARGS render ${ml} --iso 0.5 --light 1,x,2 -o out.png
  EXPECT "light '1,x,2' is not a direction")
isokd_cli_test(opacity_out_of_range EXIT 1 ARGS render ${ml} --iso 0.5 --opacity 1.5 -o out.png
  EXPECT "--opacity.*1.5")
isokd_cli_test(opacity_too_many EXIT 1 ARGS render ${ml} --iso 0.5 --opacity 0.5,0.5 -o out.png
  EXPECT "more --opacity values \\(2\\) than iso-values \\(1\\)")
isokd_cli_test(stats_json EXIT 0 ARGS stats ${ml} --iso 0.5 --size 64 --json
  JSON_KEYS "nodes;max_depth;tree_bytes;build_seconds;render_seconds;intersect_calls;ray_box_tests;volume_accesses;kernel"
  JSON_ZERO "occlusion_rays" EXPECT "\"kernel\": \"(sse2|avx2|avx512)\"")
# The frame kernel forced narrower through ISOKD_ISA; a name it does not know is one line.
isokd_cli_test(stats_isa_sse2 EXIT 0 ARGS stats ${ml} --iso 0.5 --size 32 --json ENV ISOKD_ISA=sse2
  EXPECT "\"kernel\": \"sse2\"")
isokd_cli_test(bad_isa EXIT 1 ARGS render ${ml} --iso 0.5 --size 32 -o out.png ENV ISOKD_ISA=avx3
  EXPECT "unknown instruction set 'avx3' \\(expected sse2, avx2 or avx512\\)")
isokd_cli_test(stats_sah_json EXIT 0 ARGS stats ${ml} --iso 0.5 --size 32 --split sah --sah-cost a --json
  JSON_KEYS "sat_bytes;sat_seconds;split;sah_cost" EXPECT "\"split\": \"sah\"")
isokd_cli_test(verify_hybrid EXIT 0 ARGS verify ${ml} --iso 0.5 --rays 5000 --split hybrid --sah-iso 0.3 --json
  JSON_ZERO "exact.mismatches")
isokd_cli_test(bad_split EXIT 1 ARGS render ${ml} --iso 1 --split bvh EXPECT "--split")
isokd_cli_test(stats_table EXIT 0 ARGS stats ${ml} --iso 0.5 --size 64 --accel none
  EXPECT "intersect calls.*ray-box tests.*volume accesses")
isokd_cli_test(verify_json EXIT 0 ARGS verify ${ml} --iso 0.5 --rays 20000 --json
  JSON_KEYS "exact;neubauer;linear;midpoint" JSON_ZERO "exact.mismatches;exact.grazing_rays;exact.kdtree.misses;exact.grid.false_hits")
isokd_cli_test(generate EXIT 0 ARGS generate torus -n 9 -o torus.vti EXPECT "wrote torus.vti")
isokd_cli_test(missing_file EXIT 1 ARGS render no_such.vti --iso 1 EXPECT "cannot read no_such.vti: no such file")
isokd_cli_test(unknown_format EXIT 1 ARGS render ${PROJECT_SOURCE_DIR}/CMakeLists.txt --iso 1 EXPECT "unknown volume format")
isokd_cli_test(no_iso EXIT 1 ARGS render ${ml} EXPECT "--iso is required")
isokd_cli_test(bad_method EXIT 1 ARGS render ${ml} --iso 1 --method cubic EXPECT "--method")
isokd_cli_test(bad_size EXIT 1 ARGS render ${ml} --iso 1 --size 0x10 EXPECT "--size expects WxH")
isokd_cli_test(bad_camera EXIT 1 ARGS render ${ml} --iso 1 --camera 30 EXPECT "--camera expects")
isokd_cli_test(bad_color EXIT 1 ARGS render ${ml} --iso 1 --color 2,0,0 EXPECT "colour '2,0,0'")
isokd_cli_test(bad_array EXIT 1 ARGS render ${ml} --iso 1 --array nope EXPECT "no point array 'nope' \\(it has: density\\)")
isokd_cli_test(raw_too_small EXIT 1 ARGS render ${ml} --iso 1 --dims 512,512,512 --type float EXPECT "bytes but --dims/--type need")
isokd_cli_test(axis_too_long_for_kdtree EXIT 1 ARGS render ${ml} --iso 1 --dims 16385,2,2 --type uint8 --size 16 -o out.png
  EXPECT "the kD-tree supports at most 16384 points per axis, got 16385")
isokd_cli_test(raw_bad_type EXIT 1 ARGS render ${ml} --iso 1 --dims 2,2,2 --type int64 EXPECT "unknown scalar type")
isokd_cli_test(iso_outside_range EXIT 0 ARGS render ${ml} --iso 5 --size 16 -o out.png EXPECT "0.0% of pixels hit")
# A camera whose coordinates overflow the view frame once used to hang the render forever.
isokd_cli_test(camera_not_finite EXIT 1 ARGS render ${ml} --iso 0.5 --camera ${CMAKE_CURRENT_SOURCE_DIR}/huge_camera.json
  -o out.png EXPECT "camera gives no finite view frame")
# A brick size near INT_MAX is one brick per axis: the grid still finds the same surface.
isokd_cli_test(grid_cell_huge EXIT 0 ARGS stats ${ml} --iso 0.5 --size 64 --accel grid --grid-cell 2147483560 --json
  EXPECT "\"hits\": [1-9]")
# Integer data at an integer iso-value (ties between data and iso-value everywhere): the shared tie
# rule leaves no ray "grazing" and no mismatch.
isokd_cli_test(verify_engine_ties EXIT 0 ARGS verify ${ISOKD_SHARED_DATA_DIR}/engine.vti --iso 120 --rays 100000 --json
  JSON_ZERO "exact.mismatches;exact.grazing_rays")

# Hardening II: each of these once crashed, lost a file or exited 0 with a wrong picture.
isokd_cli_test(threads_huge EXIT 0 ARGS render ${ml} --iso 0.5 --size 64 --threads 100000 -o out.png
  EXPECT "64x64, exact \\+ kdtree, [1-9][0-9.]*% of pixels hit")
isokd_cli_test(tile_huge EXIT 0 ARGS render ${ml} --iso 0.5 --size 64 --tile 2147483647 -o out.png
  EXPECT "64x64, exact \\+ kdtree, [1-9][0-9.]*% of pixels hit")
isokd_cli_test(output_is_input EXIT 1 COPY ${ml} ARGS render marschner_lobb.vti --iso 0.5 --size 16 -o ./marschner_lobb.vti
  EXPECT "the output ./marschner_lobb.vti is the input file marschner_lobb.vti")
isokd_cli_test(output_is_camera EXIT 1 COPY ${CMAKE_CURRENT_SOURCE_DIR}/cameras/width_zero.json ARGS render ${ml} --iso 0.5
  --camera width_zero.json -o width_zero.json EXPECT "is the input file width_zero.json")
# (add_test keeps the empty argument that a list passed to isokd_cli_test would drop)
add_test(NAME cli.iso_empty COMMAND isokd render ${ml} --iso "" -o out.png WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli.iso_empty PROPERTIES LABELS Apps PASS_REGULAR_EXPRESSION "--iso: an empty value is not a number")
isokd_cli_test(rays_zero EXIT 1 ARGS verify ${ml} --iso 0.5 --rays 0 EXPECT "--rays: must be a positive number, got '0' \\(see")
foreach(width zero negative huge)
  isokd_cli_test(camera_width_${width} EXIT 1 ARGS render ${ml} --iso 0.5
    --camera ${CMAKE_CURRENT_SOURCE_DIR}/cameras/width_${width}.json -o out.png
    EXPECT "\"W\" must be an image width of 1..32768 pixels")
endforeach()
# A corrupt .vti: the tool's one line only (RunIsokd checks stderr); VTK's log only with --verbose.
isokd_cli_test(corrupt_vti_one_line EXIT 1 COPY ${CMAKE_CURRENT_SOURCE_DIR}/corrupt.vti ARGS render corrupt.vti --iso 1
  EXPECT "cannot read corrupt.vti: Error parsing input file")

# isokd pick: the exact surface point under pixels (Core's Picking tests check it against render).
set(sphere ${PROJECT_SOURCE_DIR}/Data/sphere.vti)
isokd_cli_test(pick_json EXIT 0 ARGS pick ${sphere} --iso 0 --size 64 --pixel 32,32 --pixel 0,0 --json
  JSON_KEYS "width;height;picks" EXPECT "\"hit\": true.*\"normal\".*\"surface\": 0.*\"hit\": false")
isokd_cli_test(pick_text EXIT 0 ARGS pick ${sphere} --iso 0 --size 64 --pixel 31.75,32.25 --pixel 1,1
  EXPECT "pixel 31.75,32.25: iso 0 at \\(.*cell \\(.*normal \\(.*pixel 1,1: miss")
isokd_cli_test(pick_outside EXIT 1 ARGS pick ${sphere} --iso 0 --size 64 --pixel 64,3
  EXPECT "--pixel 64,3 lies outside the 64x64 image")
isokd_cli_test(pick_not_a_point EXIT 1 ARGS pick ${sphere} --iso 0 --size 64 --pixel nan,3
  EXPECT "--pixel expects X,Y, got 'nan,3'")
isokd_cli_test(pick_no_pixel EXIT 1 ARGS pick ${sphere} --iso 0 EXPECT "--pixel is required")
