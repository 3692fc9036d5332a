# The `lucent` command as a user runs it: end-to-end renders and one-line errors.
if(NOT TARGET lucent)
  return()
endif()
set(expect_error ${PROJECT_SOURCE_DIR}/tests/scene/ExpectCliError.cmake)
function(lucent_render_error name expect)
  add_test(NAME lucent_render.${name}
           COMMAND ${CMAKE_COMMAND} -DLUCENT=$<TARGET_FILE:lucent> "-DARGS=${ARGN}" "-DEXPECT=${expect}"
                   -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/errors -P ${expect_error})
endfunction()
lucent_render_error(RejectsAMissingInput "^lucent: missing.ply: cannot open" render missing.ply -o out.png)
lucent_render_error(RejectsAnUnknownImageType "^lucent: out.jpg: output must end in .png or .pfm"
                    render missing.ply -o out.jpg)
lucent_render_error(RejectsKdAboveOne "^lucent: --kd: must lie in \\[0, 1\\], got 1.5" render missing.ply -o out.png --kd 1.5)
lucent_render_error(RejectsABadSize "^lucent: --size: expected WxH such as 1920x1080, got '640'"
                    render missing.ply -o out.png --size 640)
lucent_render_error(RejectsBackgroundAboveOne "^lucent: --bg: components are floats in \\[0, 1\\], got 1.2"
                    render missing.ply -o out.png --bg 0.5,1.2,0)
lucent_render_error(RejectsAViewPresetInWorldSpace "^lucent: --light: 'front' is not a world-space preset"
                    render missing.ply -o out.png --light-space world --light front)
lucent_render_error(RejectsOpacityOne "^lucent: --opacity: must lie in \\(0, 1\\), got 1" render missing.ply -o out.png --opacity 1)
# Library errors name RenderRequest fields ("point_size: ..."); the CLI says the flag.
lucent_render_error(NamesTheFlagOfALibraryField "^lucent: --point-size: must lie in \\(0, 64\\], got 70"
                    render missing.ply -o out.png --point-size 70)
lucent_render_error(NamesTheFlagOfATwoWordField "^lucent: --eye: is the same point as look_at"
                    render missing.ply -o out.png --eye 1,2,3 --look-at 1,2,3)
lucent_render_error(RejectsAnUnknownColourMode "^lucent: --color: expected rgb, intensity, height, class or uniform"
                    render missing.ply -o out.png --color sepia)
# --opacity per input and --opacity-by per class: each malformed token says what is wrong.
lucent_render_error(RejectsOneOpacityPerInputTooMany "^lucent: --opacity: 3 values for 2 inputs: give one for all inputs or one per input"
                    render a.ply b.ply -o out.png --opacity 0.1,0.2,0.3)
lucent_render_error(RejectsAMalformedOpacityList "^lucent: --opacity: expected A or A,B,... \\(one per input\\), numbers in \\(0, 1\\), got '0.1,,0.2'"
                    render a.ply b.ply -o out.png --opacity 0.1,,0.2)
lucent_render_error(RejectsOpacityPerInputWithNaturalDensity "^lucent: --natural-density: not with one opacity per input"
                    render a.ply b.ply -o out.png --opacity 0.1,0.2 --natural-density)
lucent_render_error(RejectsAnOpacityByWithoutAttribute "^lucent: --opacity-by: expected ATTR=VALUE:OPACITY,... such as class=2:0.8,6:0, got '2:0.5'"
                    render missing.ply -o out.png --opacity-by 2:0.5)
lucent_render_error(RejectsAnOpacityByEntryWithoutOpacity "^lucent: --opacity-by: expected VALUE:OPACITY, got '6' in 'class=2:0.8,6'"
                    render missing.ply -o out.png --opacity-by class=2:0.8,6)
lucent_render_error(RejectsAnOpacityByValueThatIsNotAnInteger "^lucent: --opacity-by: value 'ground' is not an integer"
                    render missing.ply -o out.png --opacity-by class=ground:0.5)
lucent_render_error(RejectsAnOpacityByOpacityThatIsNotANumber "^lucent: --opacity-by: opacity 'x' of value 2 is not a number"
                    render missing.ply -o out.png --opacity-by class=2:x)
lucent_render_error(RejectsAnOpacityByOpacityOfOne "^lucent: --opacity-by: opacity of value 2 must lie in \\[0, 1\\) \\(0 hides\\), got 1"
                    render missing.ply -o out.png --opacity-by class=2:1)
lucent_render_error(RejectsAnOpacityByValueGivenTwice "^lucent: --opacity-by: value 2 is given twice"
                    render missing.ply -o out.png --opacity-by class=2:0.5,2:0)

add_test(NAME lucent_render.EndToEnd
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_end_to_end.sh $<TARGET_FILE:lucent> ${CMAKE_CURRENT_BINARY_DIR}/e2e)
add_test(NAME lucent_laz.EndToEnd
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/laz_end_to_end.sh $<TARGET_FILE:lucent> ${CMAKE_CURRENT_BINARY_DIR}/laz
                 ${LUCENT_SHARED_DATA_DIR})
add_test(NAME lucent_out_of_core.EndToEnd
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/out_of_core_end_to_end.sh $<TARGET_FILE:lucent> ${CMAKE_CURRENT_BINARY_DIR}/out_of_core)
add_test(NAME lucent_planes.EndToEnd
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/planes_end_to_end.sh $<TARGET_FILE:lucent> ${CMAKE_CURRENT_BINARY_DIR}/planes)
add_test(NAME lucent_animate.EndToEnd
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/animate_end_to_end.sh $<TARGET_FILE:lucent> ${CMAKE_CURRENT_BINARY_DIR}/animate)
# Clip and edge options (FigureOptions.h): each malformed token says what is wrong.
lucent_render_error(RejectsAShortClipBox "^lucent: --clip-box: expected xmin,ymin,zmin,xmax,ymax,zmax \\(world units\\), got '1,2,3'"
                    render missing.ply -o out.png --clip-box 1,2,3)
lucent_render_error(RejectsAnInsideOutClipBox "^lucent: --clip-box: each min must be <= its max, got '1,0,0,0,1,1'"
                    render missing.ply -o out.png --clip-box 1,0,0,0,1,1)
lucent_render_error(RejectsANegativeSlab "^lucent: --clip-slab: the thickness must be >= 0, got 'z:0:-3'"
                    render missing.ply -o out.png --clip-slab z:0:-3)
lucent_render_error(RejectsASectionWithoutOffset "^lucent: --section: expected nx,ny,nz:OFFSET or AXIS:OFFSET"
                    render missing.ply -o out.png --section 1,0,0)
lucent_render_error(RejectsInvertWithoutAClip "^lucent: --clip-invert: there is no clip box, slab or section to invert"
                    render missing.ply -o out.png --clip-invert)
lucent_render_error(RejectsEdgeOptionsWithoutEdges "^lucent: --edges: is off: the edge strength, threshold and colour need it"
                    render missing.ply -o out.png --edge-strength 2)
lucent_render_error(RejectsAnEdgeThresholdOutOfRange "^lucent: --edge-threshold: must lie in \\(0, 1/3\\)"
                    render missing.ply -o out.png --edges --edge-threshold 0.5)
add_test(NAME lucent_figures.EndToEnd
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/figures_end_to_end.sh $<TARGET_FILE:lucent> ${CMAKE_CURRENT_BINARY_DIR}/figures)
add_test(NAME lucent_render.ClipAndEdgesEndToEnd
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/clip_edges_end_to_end.sh $<TARGET_FILE:lucent> ${CMAKE_CURRENT_BINARY_DIR}/clip_edges)
add_test(NAME lucent_render.PhotoAndPrintEndToEnd
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/photo_print_end_to_end.sh $<TARGET_FILE:lucent> ${CMAKE_CURRENT_BINARY_DIR}/photo_print)
# mpirun -np 1, 2, 3 against the plain binary (skips outside CI where MPI was not built;
# fails there under CI=true).
add_test(NAME lucent_mpi.EndToEnd
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_end_to_end.sh $<TARGET_FILE:lucent> ${CMAKE_CURRENT_BINARY_DIR}/mpi
                 ${LUCENT_WITH_MPI})
set_tests_properties(lucent_mpi.EndToEnd PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# mpirun -np 1, 2, 3 normals where the ranks split the file, against the plain binary.
add_test(NAME lucent_mpi.NormalsEndToEnd
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_normals_end_to_end.sh $<TARGET_FILE:lucent>
                 ${CMAKE_CURRENT_BINARY_DIR}/mpi_normals ${LUCENT_WITH_MPI})
set_tests_properties(lucent_mpi.NormalsEndToEnd PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
