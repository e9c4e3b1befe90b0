#pragma once
// Pixel measures the GUI tests assert on, and where their screenshots go.
#include <QColor>
#include <QImage>
#include <QString>

namespace traverse::gui::test {

// Share of pixels (0..1) whose colour differs from `background` by more than `tolerance` in
// some channel.
double nonBackgroundFraction(const QImage& image, const QColor& background, int tolerance = 8);

// Share of pixels (0..1) that differ between two images of the same size by more than
// `tolerance` in some channel; 1 when the sizes differ.
double differingFraction(const QImage& a, const QImage& b, int tolerance = 8);

// Share of pixels that are strongly coloured (HSV saturation and value both > 0.5): the
// colour-mapped points, as opposed to the grey widgets and the dark background.
double saturatedFraction(const QImage& image);

// Saves `image` as <artifacts>/<name>.png, prints the path and returns it (empty on failure).
QString saveArtifact(const QImage& image, const QString& name);

}  // namespace traverse::gui::test
