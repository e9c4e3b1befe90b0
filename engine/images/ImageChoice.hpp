#pragma once
// The frame chosen for one pose-tree keyframe and one camera, with every candidate's score.
// Plain data (std only) so SlamKeyframe and the GUI can hold it.
#include <string>
#include <vector>

namespace traverse::images {

struct ImageCandidate {
  double stamp = 0.0;  // [s] header time of the frame (ROS time)
  double score = 0.0;  // focus score, see Focus.hpp (higher = sharper)
};

struct ImageChoice {
  std::string camera;  // "front" (from the topic, see cameraName())
  std::string topic;   // "/camera/front/image_raw/compressed"
  double stamp = 0.0;  // [s] header time of the chosen frame
  double score = 0.0;  // its focus score
  std::string file;    // relative to the output folder: "images/kf0003_front.jpg"; empty
                       // when the frames were only scored
  std::vector<ImageCandidate> candidates;  // every frame considered, time order (incl. chosen)
};

}  // namespace traverse::images
