#include "SplatProp.hpp"

#include <vtkMatrix3x3.h>
#include <vtkMatrix4x4.h>
#include <vtkObjectFactory.h>
#include <vtkOpenGLCamera.h>
#include <vtkOpenGLQuadHelper.h>
#include <vtkOpenGLRenderUtilities.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkOpenGLRenderer.h>
#include <vtkOpenGLShaderCache.h>
#include <vtkOpenGLState.h>
#include <vtkPlane.h>
#include <vtkShaderProgram.h>
#include <vtkTextureObject.h>
#include <vtk_glew.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <thread>

namespace traverse::gui {
namespace {

// The drawn texels as they are, and their depth (nothing drawn: depth 1, discarded).
std::string fragmentShader() {
  std::string fs = vtkOpenGLRenderUtilities::GetFullScreenQuadFragmentShaderTemplate();
  vtkShaderProgram::Substitute(fs, "//VTK::FSQ::Decl",
                               "uniform sampler2D colourTexture;\n"
                               "uniform sampler2D depthTexture;\n");
  vtkShaderProgram::Substitute(fs, "//VTK::FSQ::Impl",
                               "  float depth = texture(depthTexture, texCoord).r;\n"
                               "  if (depth >= 1.0) discard;\n"
                               "  gl_FragData[0] = texture(colourTexture, texCoord);\n"
                               "  gl_FragDepth = depth;\n");
  return fs;
}

}  // namespace

vtkStandardNewMacro(SplatProp);

SplatProp::SplatProp() = default;
SplatProp::~SplatProp() = default;

void SplatProp::setSets(std::vector<Set> sets, const Eigen::Vector3d& shift) {
  sets_ = std::move(sets);
  shift_ = shift;
  Modified();
}

void SplatProp::setPointSize(float pixels) {
  pointSize_ = std::max(1, static_cast<int>(std::lround(pixels)));
  Modified();
}

void SplatProp::setPlainColour(std::uint32_t rgba) {
  plain_ = rgba;
  Modified();
}

void SplatProp::setHidePlane(vtkPlane* plane) {
  hide_ = plane;
  Modified();
}

void SplatProp::setSceneBounds(const double bounds[6]) {
  std::copy(bounds, bounds + 6, bounds_);
}

double* SplatProp::GetBounds() {
  return bounds_[0] <= bounds_[1] ? bounds_ : nullptr;
}

int SplatProp::RenderOpaqueGeometry(vtkViewport* viewport) {
  auto* renderer = vtkOpenGLRenderer::SafeDownCast(viewport);
  if (renderer == nullptr || renderer->GetSelector() != nullptr || sets_.empty()) return 0;
  auto* window = vtkOpenGLRenderWindow::SafeDownCast(renderer->GetRenderWindow());
  if (window == nullptr) return 0;
  int width = 0, height = 0, x = 0, y = 0;
  renderer->GetTiledSizeAndOrigin(&width, &height, &x, &y);
  if (width <= 0 || height <= 0) return 0;

  // Clip from VTK coordinates: the camera's matrices as VTK's own mappers take them (tiles
  // and stereo included; VTK keeps them transposed for GL), then from a set's frame.
  auto* camera = vtkOpenGLCamera::SafeDownCast(renderer->GetActiveCamera());
  if (camera == nullptr) return 0;
  vtkMatrix4x4 *viewFromScene = nullptr, *clipFromView = nullptr, *clipFromSceneT = nullptr;
  vtkMatrix3x3* normals = nullptr;
  camera->GetKeyMatrices(renderer, viewFromScene, normals, clipFromView, clipFromSceneT);
  Eigen::Matrix4d clipFromScene;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) clipFromScene(r, c) = clipFromSceneT->GetElement(c, r);
  }
  Eigen::Matrix4d sceneFromLocal = Eigen::Matrix4d::Identity();
  sceneFromLocal.block<3, 1>(0, 3) = shift_;
  const Eigen::Matrix4f clipFromLocal = (clipFromScene * sceneFromLocal).cast<float>();
  Eigen::Vector4f hide(0, 0, 0, 1);
  if (hide_ != nullptr) {
    const Eigen::Vector3d n(hide_->GetNormal()), o(hide_->GetOrigin());
    hide << n.cast<float>(), static_cast<float>(n.dot(shift_ - o));
  }
  std::vector<SplatSet> sets;
  sets.reserve(sets_.size());
  for (const Set& s : sets_) sets.push_back({s.points, s.rgba, s.count, clipFromLocal, hide});
  SplatSettings settings;
  settings.width = width;
  settings.height = height;
  settings.pointSize = pointSize_;
  settings.plain = plain_;
  settings.threads = static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 4u));
  splat(sets, settings, image_);
  if (image_.rowMax < image_.rowMin) return 0;

  // Only the drawn rectangle goes to GL: packed, drawn through a viewport of its size.
  const int w = image_.colMax - image_.colMin + 1, h = image_.rowMax - image_.rowMin + 1;
  packedRgba_.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  packedDepth_.resize(packedRgba_.size());
  for (int row = 0; row < h; ++row) {
    const std::size_t from =
        static_cast<std::size_t>(image_.rowMin + row) * static_cast<std::size_t>(width) +
        static_cast<std::size_t>(image_.colMin);
    const std::size_t to = static_cast<std::size_t>(row) * static_cast<std::size_t>(w);
    for (int col = 0; col < w; ++col) {
      packedRgba_[to + std::size_t(col)] = image_.pixels[from + std::size_t(col)].rgba;
      packedDepth_[to + std::size_t(col)] = image_.pixels[from + std::size_t(col)].depth;
    }
  }
  colour_->SetContext(window);
  depth_->SetContext(window);
  colour_->Create2DFromRaw(static_cast<unsigned>(w), static_cast<unsigned>(h), 4, VTK_UNSIGNED_CHAR,
                           packedRgba_.data());
  depth_->Create2DFromRaw(static_cast<unsigned>(w), static_cast<unsigned>(h), 1, VTK_FLOAT,
                          packedDepth_.data());
  if (!quad_) {
    const std::string fs = fragmentShader();
    quad_ = std::make_unique<vtkOpenGLQuadHelper>(
        window, vtkOpenGLRenderUtilities::GetFullScreenQuadVertexShader().c_str(), fs.c_str(), "");
  } else {
    window->GetShaderCache()->ReadyShaderProgram(quad_->Program);
  }
  if (quad_->Program == nullptr) return 0;
  vtkOpenGLState* state = window->GetState();
  vtkOpenGLState::ScopedglViewport savedViewport(state);
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  state->vtkglEnable(GL_DEPTH_TEST);
  state->vtkglDepthMask(GL_TRUE);
  state->vtkglViewport(x + image_.colMin, y + image_.rowMin, w, h);
  colour_->Activate();
  depth_->Activate();
  quad_->Program->SetUniformi("colourTexture", colour_->GetTextureUnit());
  quad_->Program->SetUniformi("depthTexture", depth_->GetTextureUnit());
  quad_->Render();
  depth_->Deactivate();
  colour_->Deactivate();
  return 1;
}

void SplatProp::ReleaseGraphicsResources(vtkWindow* window) {
  quad_.reset();
  colour_->ReleaseGraphicsResources(window);
  depth_->ReleaseGraphicsResources(window);
}

}  // namespace traverse::gui
