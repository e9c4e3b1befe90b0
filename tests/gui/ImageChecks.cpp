#include "ImageChecks.hpp"

#include <QDir>
#include <QTextStream>
#include <cstdlib>

namespace traverse::gui::test {
namespace {

bool differs(QRgb a, QRgb b, int tolerance) {
  return std::abs(qRed(a) - qRed(b)) > tolerance || std::abs(qGreen(a) - qGreen(b)) > tolerance ||
         std::abs(qBlue(a) - qBlue(b)) > tolerance;
}

template <class Predicate>
double fraction(const QImage& image, Predicate predicate) {
  if (image.isNull()) return 0.0;
  const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
  long long hits = 0;
  for (int y = 0; y < rgb.height(); ++y) {
    const auto* row = reinterpret_cast<const QRgb*>(rgb.constScanLine(y));
    for (int x = 0; x < rgb.width(); ++x) hits += predicate(x, y, row[x]) ? 1 : 0;
  }
  return static_cast<double>(hits) / (static_cast<double>(rgb.width()) * rgb.height());
}

}  // namespace

double nonBackgroundFraction(const QImage& image, const QColor& background, int tolerance) {
  const QRgb bg = background.rgb();
  return fraction(image, [&](int, int, QRgb p) { return differs(p, bg, tolerance); });
}

double differingFraction(const QImage& a, const QImage& b, int tolerance) {
  if (a.size() != b.size() || a.isNull()) return 1.0;
  const QImage other = b.convertToFormat(QImage::Format_RGB32);
  return fraction(a, [&](int x, int y, QRgb p) {
    return differs(p, reinterpret_cast<const QRgb*>(other.constScanLine(y))[x], tolerance);
  });
}

double saturatedFraction(const QImage& image) {
  return fraction(image, [](int, int, QRgb p) {
    const QColor c(p);
    return c.hsvSaturationF() > 0.5 && c.valueF() > 0.5;
  });
}

QString saveArtifact(const QImage& image, const QString& name) {
  const QString dir = QStringLiteral(TRAVERSE_GUI_ARTIFACTS);
  QDir().mkpath(dir);
  const QString path = dir + QLatin1Char('/') + name + QStringLiteral(".png");
  if (!image.save(path, "PNG")) return {};
  QTextStream(stdout) << "screenshot: " << path << "\n";
  return path;
}

}  // namespace traverse::gui::test
