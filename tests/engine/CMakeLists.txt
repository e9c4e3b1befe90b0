add_subdirectory(core)
foreach(dir io/bag io/cloud io/rosbag2 io/messages sensors sim images slam slam/pantilt measure
    project)
  add_subdirectory(${dir})
endforeach()
