#include "MeasureTool.hpp"

#include <QKeyEvent>
#include <QMouseEvent>
#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

#include "MeasurementStore.hpp"
#include "window/CloudView.hpp"

namespace traverse::gui {
namespace {

constexpr int kClickSlop = 4;  // [px] a press and release closer than this is a click

using measure::MeasurementKind;

struct Colour {
  unsigned char r, g, b;
};
constexpr Colour kDone{255, 214, 0};      // stored measurements
constexpr Colour kPending{0, 230, 255};   // the picks of the one being made
constexpr Colour kWalls{255, 110, 200};   // wall-to-wall feet from a section

}  // namespace

struct MeasureTool::Overlay {
  vtkSmartPointer<vtkRenderWindow> window;  // kept: the view may be gone before the tool
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkPolyData> poly;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkActor> actor;
};

MeasureTool::MeasureTool(CloudView* view, MeasurementStore* store, QObject* parent)
    : QObject(parent), view_(view), store_(store), overlay_(std::make_unique<Overlay>()) {
  view_->renderWidget()->installEventFilter(this);
  vtkRenderer* main = view_->renderer();
  vtkRenderWindow* window = main->GetRenderWindow();
  overlay_->window = window;
  window->SetNumberOfLayers(2);
  overlay_->renderer->SetLayer(1);
  overlay_->renderer->InteractiveOff();
  overlay_->renderer->SetActiveCamera(main->GetActiveCamera());
  overlay_->mapper->SetInputData(overlay_->poly);
  overlay_->mapper->SetScalarModeToUseCellData();
  overlay_->actor->SetMapper(overlay_->mapper);
  overlay_->actor->GetProperty()->SetPointSize(10.0f);
  overlay_->actor->GetProperty()->SetLineWidth(3.0f);
  overlay_->actor->GetProperty()->SetRenderPointsAsSpheres(true);
  overlay_->actor->GetProperty()->LightingOff();
  overlay_->renderer->AddActor(overlay_->actor);
  window->AddRenderer(overlay_->renderer);
  connect(store_, &MeasurementStore::changed, this, &MeasureTool::redraw);
}

MeasureTool::~MeasureTool() { overlay_->window->RemoveRenderer(overlay_->renderer); }

void MeasureTool::setMode(Mode mode) {
  pending_.clear();
  mode_ = mode;
  emit modeChanged(mode);
  redraw();
}

bool MeasureTool::clickAt(const QPoint& pos) {
  if (mode_ == Mode::None) return false;
  const auto hit = view_->pick(pos);
  if (!hit) {
    emit missed();
    return false;
  }
  pending_.push_back(hit->world);
  emit picked(hit->world);
  const bool two = mode_ != Mode::Polyline;
  if (two && pending_.size() == 2) {
    complete();
  } else {
    redraw();
  }
  return true;
}

void MeasureTool::finish() {
  if (mode_ == Mode::Polyline && pending_.size() >= 2) complete();
}

void MeasureTool::cancel() {
  pending_.clear();
  redraw();
}

void MeasureTool::complete() {
  std::vector<Eigen::Vector3d> points;
  points.swap(pending_);
  if (mode_ == Mode::SectionLine) {
    setMode(Mode::None);
    emit sectionLineDrawn(points.front(), points.back());
    return;
  }
  const MeasurementKind kind = mode_ == Mode::Distance   ? MeasurementKind::Distance
                               : mode_ == Mode::Polyline ? MeasurementKind::Polyline
                                                         : MeasurementKind::HeightDifference;
  auto made = measure::makeMeasurement(store_->nextName(kind).toStdString(), kind,
                                       std::move(points));
  if (made) store_->add(std::move(*made));  // redraws through changed()
  redraw();
}

void MeasureTool::redraw() {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> verts, lines;
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetNumberOfComponents(3);
  const Eigen::Vector3d origin = view_->sceneOrigin();
  std::vector<Colour> vertColours, lineColours;
  auto addPath = [&](const std::vector<Eigen::Vector3d>& path, Colour colour) {
    std::vector<vtkIdType> ids;
    for (const auto& p : path) {
      const Eigen::Vector3d v = p - origin;
      ids.push_back(points->InsertNextPoint(v.x(), v.y(), v.z()));
      verts->InsertNextCell(1, &ids.back());
      vertColours.push_back(colour);
    }
    if (ids.size() >= 2) {
      lines->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
      lineColours.push_back(colour);
    }
  };
  for (const auto& m : store_->list().items()) {
    addPath(m.points, m.kind == MeasurementKind::WallToWall ? kWalls : kDone);
  }
  addPath(pending_, kPending);
  // vtkPolyData orders cells verts first, then lines.
  for (const Colour& c : vertColours) colours->InsertNextTuple3(c.r, c.g, c.b);
  for (const Colour& c : lineColours) colours->InsertNextTuple3(c.r, c.g, c.b);
  overlay_->poly->Initialize();
  overlay_->poly->SetPoints(points);
  overlay_->poly->SetVerts(verts);
  overlay_->poly->SetLines(lines);
  overlay_->poly->GetCellData()->SetScalars(colours);
  overlay_->poly->Modified();
  view_->render();
}

bool MeasureTool::eventFilter(QObject* watched, QEvent* event) {
  if (watched != view_->renderWidget() || mode_ == Mode::None) {
    return QObject::eventFilter(watched, event);
  }
  switch (event->type()) {
    case QEvent::MouseButtonPress: {
      auto* mouse = static_cast<QMouseEvent*>(event);
      pressed_ = mouse->button() == Qt::LeftButton;
      pressAt_ = mouse->pos();
      if (mouse->button() == Qt::RightButton && mode_ == Mode::Polyline) {
        finish();
        return true;
      }
      break;
    }
    case QEvent::MouseButtonRelease: {
      auto* mouse = static_cast<QMouseEvent*>(event);
      if (pressed_ && mouse->button() == Qt::LeftButton &&
          (mouse->pos() - pressAt_).manhattanLength() <= kClickSlop) {
        clickAt(mouse->pos());
      }
      pressed_ = false;
      break;
    }
    case QEvent::MouseButtonDblClick:
      pressed_ = false;
      if (mode_ == Mode::Polyline) finish();
      return true;
    case QEvent::KeyPress: {
      const int key = static_cast<QKeyEvent*>(event)->key();
      if (key == Qt::Key_Escape) {
        cancel();
        return true;
      }
      if (key == Qt::Key_Return || key == Qt::Key_Enter) {
        finish();
        return true;
      }
      break;
    }
    default: break;
  }
  return QObject::eventFilter(watched, event);
}

}  // namespace traverse::gui
