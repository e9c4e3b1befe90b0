#pragma once
// The Acquire dock (touch-sized controls, usable on a 1280×800 tablet): the devices to use
// (VLP-16 UDP HOST:PORT, Hokuyo HOST:PORT, RPLidar and pan-tilt serial lines, webcams),
// Connect / Disconnect, a row per device (state, rate, messages, last event), the bag to
// record to with Record, Marker and Stop and the recording's elapsed time, messages and bag
// size, and "Process this recording"; Pause / Resume, the disk minutes left (red under the
// session's threshold) and a reminder after a length the operator sets (minutes). It shows an AcquireSession and asks it; the session does
// the work. Threading: UI thread only.
#include <QDockWidget>

#include "core/Result.hpp"
#include "devices/Recorder.hpp"

class QCheckBox;
class QSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QTableWidget;

namespace traverse::gui {

class AcquireSession;

class AcquireDock : public QDockWidget {
  Q_OBJECT

 public:
  AcquireDock(AcquireSession* session, QWidget* parent);

  // The devices as the fields give them; a one-sentence error for a bad address.
  Result<devices::RecorderSettings> deviceSettings() const;
  // The fields and their checks set from `s` (a device it does not name is unchecked; the
  // VLP-16's position port is kept for deviceSettings()).
  void setDeviceFields(const devices::RecorderSettings& s);
  void setBagPath(const QString& path);
  QString bagPath() const;
  void setStatus(const QString& sentence);
  QString statusText() const;
  QString diskText() const;  // the disk line shown while recording
  void setProcessEnabled(bool enabled);

 signals:
  void connectClicked();
  void recordClicked();
  void processClicked();
  void chooseBagClicked();
  void loadRigClicked();
  void saveRigClicked();

 private:
  void update();
  void updateDisk();
  QWidget* buildDevices();
  QWidget* buildRecording();

  AcquireSession* session_;
  QCheckBox* vlp16On_;
  QLineEdit* vlp16_;
  int positionPort_ = 8308;  // the VLP-16's position port (-1: none) for a given data port
  QCheckBox* hokuyoOn_;
  QLineEdit* hokuyo_;
  QCheckBox* rplidarOn_;
  QLineEdit* rplidar_;
  QCheckBox* pantiltOn_;
  QLineEdit* pantilt_;
  QCheckBox* webcamsOn_;
  QLineEdit* webcams_;
  QPushButton* loadRig_;
  QPushButton* saveRig_;
  QPushButton* connect_;
  QPushButton* disconnect_;
  QLabel* state_;
  QTableWidget* table_;
  QLineEdit* bag_;
  QPushButton* chooseBag_;
  QPushButton* record_;
  QPushButton* marker_;
  QPushButton* pause_;
  QSpinBox* reminder_;
  QLabel* disk_;
  QPushButton* stop_;
  QLabel* figures_;
  QPushButton* process_;
  QLabel* status_;
};

}  // namespace traverse::gui
