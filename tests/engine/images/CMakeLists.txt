find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json 3 REQUIRED)
traverse_add_test(images_tests
  SOURCES FocusTest.cpp SharedViewTest.cpp ImageSelectionTest.cpp
  LIBS traverse_images traverse_sim traverse_slam traverse_bag traverse_messages
       nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs
  LABELS images)
