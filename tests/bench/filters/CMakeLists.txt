# Cloud filters beside PCL's own. PCL's filters, search and surface components are linked
# here only (their templates for PointXYZ come precompiled with the library).
find_package(PCL 1.13 QUIET COMPONENTS common filters search kdtree surface)
if(PCL_FOUND)
  add_executable(filter_bench FilterBench.cpp)
  target_include_directories(filter_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(filter_bench PRIVATE ${PCL_DEFINITIONS})
  target_link_libraries(filter_bench PRIVATE traverse_filters traverse_cloudio ${PCL_LIBRARIES})
else()
  message(STATUS "PCL filters not found: filter_bench not built")
endif()
