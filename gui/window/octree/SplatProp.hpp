#pragma once
// A VTK prop that draws point sets splatted on the CPU (PointSplat.hpp): in the opaque pass
// it projects the sets with the renderer's camera, uploads the drawn rectangle's colour and
// depth as two textures and draws them as one quad that writes gl_FragDepth, so that other
// props, eye-dome lighting (which reads the depth) and later frames treat the points as if
// GL had drawn them. Used by OctreeLayer for an indexed cloud's tiles: with software GL the
// per-point cost drops from ~0.5 us of CPU (a GL point primitive in llvmpipe) to ~0.1 us (a
// projection and a few depth tests), on both cores.
//
// Coordinates: a set's points are local floats placed at `shift` in VTK coordinates (like an
// actor's position). Threading: UI thread (it renders); the sets must stay alive and
// unchanged until setSets is called again or the prop is gone.
#include <vtkNew.h>
#include <vtkProp.h>
#include <vtkSmartPointer.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "PointSplat.hpp"

class vtkOpenGLQuadHelper;
class vtkPlane;
class vtkTextureObject;

namespace traverse::gui {

class SplatProp : public vtkProp {
 public:
  static SplatProp* New();
  vtkTypeMacro(SplatProp, vtkProp)

      struct Set {
    const Eigen::Vector3f* points = nullptr;
    const std::uint32_t* rgba = nullptr;  // null: the plain colour
    std::size_t count = 0;
  };
  void setSets(std::vector<Set> sets, const Eigen::Vector3d& shift);
  void setPointSize(float pixels);
  void setPlainColour(std::uint32_t rgba);
  void setHidePlane(vtkPlane* plane);  // points on its negative side are hidden; null: none
  void setSceneBounds(const double bounds[6]);  // what GetBounds reports

  int RenderOpaqueGeometry(vtkViewport* viewport) override;
  vtkTypeBool HasTranslucentPolygonalGeometry() override { return 0; }
  double* GetBounds() override;
  void ReleaseGraphicsResources(vtkWindow* window) override;

 protected:
  SplatProp();
  ~SplatProp() override;

 private:
  SplatProp(const SplatProp&) = delete;
  void operator=(const SplatProp&) = delete;

  std::vector<Set> sets_;
  Eigen::Vector3d shift_ = Eigen::Vector3d::Zero();
  int pointSize_ = 2;
  std::uint32_t plain_ = 0xffccccccu;
  vtkSmartPointer<vtkPlane> hide_;
  double bounds_[6] = {0, -1, 0, -1, 0, -1};
  SplatImage image_;
  std::vector<std::uint32_t> packedRgba_;  // the drawn rectangle, rows bottom-up
  std::vector<float> packedDepth_;
  vtkNew<vtkTextureObject> colour_;
  vtkNew<vtkTextureObject> depth_;
  std::unique_ptr<vtkOpenGLQuadHelper> quad_;
};

}  // namespace traverse::gui
