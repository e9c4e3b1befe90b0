# Point-cloud readers (PLY, PCD, LAS, XYZ): seeds are small real files plus a generated PLY.
traverse_add_fuzzer(cloud
  SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/cloud_fuzz.cpp
  LIBS traverse_cloudio
  SEEDS
    ${TRAVERSE_SHARED_DATA}/pointcloud/pcd/bun0_ascii.pcd
    ${TRAVERSE_SHARED_DATA}/pointcloud/las/simple.las
    ${TRAVERSE_SHARED_DATA}/pointcloud/las/test1_4.las
    ${CMAKE_CURRENT_SOURCE_DIR}/seeds/cloud)
