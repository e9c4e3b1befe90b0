# engine/images: focus measure of camera frames and the least-blurred frame per pose-tree
# keyframe and camera (issue 4 item 6), candidates compared on their shared view (ECC from
# opencv_video). OpenCV stays private.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs video)

traverse_engine_module(traverse_images
  SOURCES Focus.cpp SharedView.cpp ImageSelection.cpp
  DEPS traverse_core traverse_bag traverse_messages
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs opencv_video)
