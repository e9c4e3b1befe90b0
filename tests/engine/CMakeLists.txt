add_subdirectory(core)
foreach(dir spatial filters io/bag io/cloud io/rosbag2 io/mcap io/recording io/messages sensors sim images slam
    slam/pantilt measure project)
  add_subdirectory(${dir})
endforeach()
add_subdirectory(segment)
add_subdirectory(labels)
add_subdirectory(classify)
add_subdirectory(compare)
add_subdirectory(bim)
add_subdirectory(mesh)
add_subdirectory(octree)
add_subdirectory(changes)
add_subdirectory(asbuilt)

# The CPU-independence check (issue: figures that held on one CPU only).
add_test(NAME isa.same_figures_with_sse2_kernels
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/isa/same_figures.sh $<TARGET_FILE:images_tests>
          $<TARGET_FILE:slam_tests>)
# It reruns the image and SLAM cases twice (best and SSE2 kernels): 338-345 s in a clean
# clone's run; two suites at once on 2 cores took it past the suite's 900 s default, so its
# hang guard is 2700 s.
set_tests_properties(isa.same_figures_with_sse2_kernels PROPERTIES LABELS "isa;images;slam"
  TIMEOUT 2700 ENVIRONMENT "TRAVERSE_SHARED_DATA=${TRAVERSE_SHARED_DATA}")
