#include "sim/SettingsJson.hpp"

#include <nlohmann/json.hpp>

namespace traverse::sim {
namespace {

using nlohmann::ordered_json;

ordered_json lidarJson(const Vlp16Settings& s) {
  return {{"firingCycle", s.firingCycle},
          {"channelSpacing", s.channelSpacing},
          {"firingsPerSweep", s.firingsPerSweep},
          {"azimuthStepDeg", s.azimuthStepDeg},
          {"rangeNoise", s.rangeNoise},
          {"rangeResolution", s.rangeResolution},
          {"minRange", s.minRange},
          {"maxRange", s.maxRange},
          {"glassReturn", s.glassReturn},
          {"glassMirror", s.glassMirror}};
}

ordered_json walkJson(const WalkSettings& s) {
  return {{"minSpeed", s.minSpeed},
          {"maxSpeed", s.maxSpeed},
          {"rampTime", s.rampTime},
          {"turnRadius", s.turnRadius},
          {"sensorHeight", s.sensorHeight},
          {"bounceAmplitude", s.bounceAmplitude},
          {"stepFrequency", s.stepFrequency},
          {"swayAmplitude", s.swayAmplitude},
          {"pitchAmplitudeDeg", s.pitchAmplitudeDeg},
          {"rollAmplitudeDeg", s.rollAmplitudeDeg},
          {"yawAmplitudeDeg", s.yawAmplitudeDeg},
          {"sampleRate", s.sampleRate}};
}

ordered_json imuJson(const ImuSettings& s) {
  return {{"rate", s.rate},
          {"gyroNoise", s.gyroNoise},
          {"gyroBias", s.gyroBias},
          {"gyroBiasWalk", s.gyroBiasWalk},
          {"accelNoise", s.accelNoise},
          {"accelBias", s.accelBias},
          {"accelBiasWalk", s.accelBiasWalk},
          {"gravity", s.gravity}};
}

ordered_json referenceJson(const ReferenceSettings& s) {
  return {{"spacing", s.spacing},
          {"maxRange", s.maxRange},
          {"maxElevationDeg", s.maxElevationDeg},
          {"viewpointStep", s.viewpointStep},
          {"candidates", s.candidates},
          {"threads", s.threads}};
}

ordered_json lossJson(const LossSettings& s) {
  ordered_json kinds = ordered_json::array();
  for (auto k : s.kinds) kinds.push_back(lossKindName(k));
  return {{"kinds", kinds},
          {"occlusionDuration", s.occlusionDuration},
          {"occlusionReturn", s.occlusionReturn},
          {"spinDuration", s.spinDuration},
          {"jumpDistance", s.jumpDistance}};
}

ordered_json camerasJson(const CameraSettings& s) {
  return {{"enabled", s.enabled},     {"width", s.width}, {"height", s.height},
          {"hfovDeg", s.hfovDeg},     {"rate", s.rate},   {"exposure", s.exposure},
          {"shakeRate", s.shakeRate}, {"noise", s.noise}, {"jpegQuality", s.jpegQuality}};
}

ordered_json rplidarJson(const RplidarSettings& s) {
  return {{"beams", s.beams},
          {"rate", s.rate},
          {"minRange", s.minRange},
          {"maxRange", s.maxRange},
          {"rangeNoise", s.rangeNoise},
          {"resolution", s.resolution},
          {"glassReturn", s.glassReturn}};
}

ordered_json roverMountJson(const RoverMountSettings& s) {
  return {{"x", s.x}, {"y", s.y}, {"z", s.z}, {"yawDeg", s.yawDeg}, {"pitchDeg", s.pitchDeg}};
}

ordered_json odometryJson(const OdometrySettings& s) {
  return {{"rate", s.rate},
          {"scaleError", s.scaleError},
          {"headingDrift", s.headingDrift},
          {"noise", s.noise}};
}

ordered_json hokuyoJson(const HokuyoSettings& s) {
  return {{"beams", s.beams},         {"fovDeg", s.fovDeg},
          {"rate", s.rate},           {"stepsPerRevolution", s.stepsPerRevolution},
          {"minRange", s.minRange},   {"maxRange", s.maxRange},
          {"noiseNear", s.noiseNear}, {"noiseFar", s.noiseFar},
          {"nearLimit", s.nearLimit}, {"glassReturn", s.glassReturn}};
}

ordered_json pantiltJson(const PanTiltSettings& s) {
  return {{"stepDeg", s.stepDeg},
          {"panDeg", s.panDeg},
          {"tiltMinDeg", s.tiltMinDeg},
          {"tiltMaxDeg", s.tiltMaxDeg},
          {"pointRate", s.pointRate},
          {"minRange", s.minRange},
          {"maxRange", s.maxRange},
          {"rangeNoise", s.rangeNoise},
          {"resolution", s.resolution},
          {"jitterDeg", s.jitterDeg},
          {"glassReturn", s.glassReturn},
          {"height", s.height},
          {"speed", s.speed},
          {"turnRate", s.turnRate},
          {"settle", s.settle},
          {"odometryScaleError", s.odometryScaleError},
          {"odometryNoise", s.odometryNoise},
          {"headingNoiseDeg", s.headingNoiseDeg}};
}

}  // namespace

std::string settingsJson(const SimulationSettings& s) {
  const ordered_json j = {{"rig", s.rig},
                          {"duration", s.duration},
                          {"seed", s.seed},
                          {"epoch", s.epoch},
                          {"startTime", s.startTime},
                          {"threads", s.threads},
                          {"writeReference", s.writeReference},
                          {"people", s.people},
                          {"velodynePoints", s.velodynePoints},
                          {"velodynePackets", s.velodynePackets},
                          {"lidar", lidarJson(s.lidar)},
                          {"walk", walkJson(s.walk)},
                          {"imu", imuJson(s.imu)},
                          {"reference", referenceJson(s.reference)},
                          {"loss", lossJson(s.loss)},
                          {"cameras", camerasJson(s.cameras)},
                          {"rplidar", rplidarJson(s.rplidar)},
                          {"roverMount", roverMountJson(s.roverMount)},
                          {"odometry", odometryJson(s.odometry)},
                          {"hokuyo", hokuyoJson(s.hokuyo)},
                          {"pantilt", pantiltJson(s.pantilt)}};
  return j.dump(2);
}

}  // namespace traverse::sim
