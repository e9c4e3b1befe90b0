#pragma once
// Focus (sharpness) score of a camera frame: how much fine detail survives blur.
//
// Score definition (the one number every Traverse output calls "score"):
//   1. the frame is converted to 8-bit grey (BT.601 luma; 16-bit images scaled by 1/256);
//   2. frames whose longer side exceeds `maxSide` are reduced by the smallest integer factor
//      that fits (area averaging), for speed on large photographs;
//   3. the central `crop` fraction of each side is kept (borders, vignetting, overlays out);
//   4. the grey image is smoothed by a Gaussian of `denoiseSigma` px (isolated-pixel noise
//      and JPEG ringing; kept small: a camera's noise floor is the same in all its frames, so
//      it does not change their order, while stronger smoothing removes the very band that
//      tells a 1.5 px motion blur from a 1.7 px one);
//   5. the directional second derivative along u = (cos p, sin p), i.e. c^2 Ixx + 2cs Ixy +
//      s^2 Iyy with central differences, is squared and averaged over the image for p = 0,
//      1, ..., 179 deg (exactly, from the six moments of the Hessian entries);
//   score = the smallest of these means, in grey levels^2 / px^4.
// Higher is sharper. Any blur lowers it; a motion blur (a walking operator's camera smears
// along one direction) removes the detail along its direction first, which the minimum over
// directions sees even when the other directions keep their texture, at whatever angle the
// smear runs. Like every focus measure it also grows with scene texture and contrast, so
// scores compare frames of similar content (the frames taken near one pose by one camera),
// not different scenes.
// Pure functions, thread-safe, deterministic.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/Result.hpp"
#include "io/messages/Messages.hpp"

namespace traverse::images {

struct FocusSettings {
  double crop = 0.9;  // (0, 1] fraction of width and height kept, centred
  int maxSide = 2000;  // [px] larger frames are reduced first; 0 = never
  double denoiseSigma = 0.3;  // [px] >= 0; 0 = no smoothing
  Status validate() const;
};

// A decoded 8-bit grey frame (row-major, width * height bytes).
struct GreyImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;
};

// Score of a grey frame. Error::invalid when it is empty or smaller than 3x3 after the crop.
Result<double> focusScore(const GreyImage& grey, const FocusSettings& settings = {});

// Decodes encoded bytes (JPEG, PNG, anything OpenCV's imgcodecs reads) to grey. `name`
// names the source in the error: Error::format("<name>: ... cannot be decoded ...").
Result<GreyImage> decodeGrey(const std::uint8_t* data, std::size_t size,
                             const std::string& name);

// Converts a sensor_msgs/Image to grey. Encodings: mono8, mono16, rgb8, bgr8, rgba8, bgra8,
// 16UC1, 8UC1, 8UC3 (as bgr); others give Error::unsupported. Sizes are checked.
Result<GreyImage> imageToGrey(const msg::Image& image, const std::string& name);

// Scores of a CompressedImage / Image message (decode + focusScore).
Result<double> focusScore(const msg::CompressedImage& image, const std::string& name,
                          const FocusSettings& settings = {});
Result<double> focusScore(const msg::Image& image, const std::string& name,
                          const FocusSettings& settings = {});

// JPEG bytes of a raw Image (colour kept where the encoding has it), quality 1..100.
Result<std::vector<std::uint8_t>> encodeJpeg(const msg::Image& image, const std::string& name,
                                             int quality = 92);

}  // namespace traverse::images
