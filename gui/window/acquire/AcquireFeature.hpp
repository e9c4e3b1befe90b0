#pragma once
// The Acquire workspace wired into the window: the Acquire menu (Acquire Workspace…), the
// Acquire dock over an AcquireSession, the live scan as a layer of the CloudView (replaced at
// each redraw, listed in no file), a default bag per recording (the project's folder when it
// is saved, else ~/Traverse/recordings; session-YYYYMMDD-HHMMSS.bag), and "Process this
// recording", which opens the SLAM Post-process dialog with the bag just written.
// Acquire > Connect to Emulated Rig (EmulatedRig.hpp): the walks simulated off the UI thread
// (once per window, into a temporary folder deleted with the window), the Hokuyo emulator
// listening on a free 127.0.0.1 port, the dock's rows set to it and to the VLP-16 on a free
// port, Connect, and the VLP-16 emulator started on the port the recorder bound; they run
// while the devices are connected (recording included) and stop at Disconnect or when the
// window closes.
// Threading: UI thread only.
#include <QFutureWatcher>
#include <QObject>
#include <QString>
#include <memory>
#include <optional>

#include "EmulatedRig.hpp"
#include "core/Result.hpp"

class QAction;
class QTemporaryDir;

namespace traverse {
struct PointCloud;
}

namespace traverse::gui {

class AcquireDock;
class AcquireSession;
class MainWindow;

class AcquireFeature : public QObject {
  Q_OBJECT

 public:
  explicit AcquireFeature(MainWindow* window);
  ~AcquireFeature() override;

  QAction* workspaceAction() const { return action_; }
  QAction* emulatedRigAction() const { return rigAction_; }
  // The emulated VLP-16 while it sends, the Hokuyo while it listens (null otherwise).
  const EmulatedVlp16* emulatedVlp16() const { return emulated_.get(); }
  const EmulatedHokuyo* emulatedHokuyo() const { return emulatedHokuyo_.get(); }
  AcquireDock* dock() const { return dock_; }
  AcquireSession* session() const { return session_; }
  int liveLayer() const { return liveLayer_; }  // -1 before the first live scan
  QString lastBag() const { return lastBag_; }  // the last recording closed
  QString defaultBagPath() const;
  void processLastRecording();  // what "Process this recording" does
  // The dock's devices from / into a rig file (devices/RigFile.hpp); the sentence shown in
  // the dock's status is returned as the error.
  Status loadRig(const QString& path);
  Status saveRig(const QString& path);
  void shutDown();              // the window closes: a recording is stopped and its bag closed

 private:
  void onConnect();
  void onRecord();
  void onEmulatedRig();
  void connectEmulatedRig();
  void onSessionState();
  void showLive(const PointCloud& cloud);

  MainWindow* window_;
  AcquireSession* session_;
  AcquireDock* dock_;
  QAction* action_;
  QAction* rigAction_;
  std::unique_ptr<QTemporaryDir> rigFolder_;  // the simulated walk
  std::optional<EmulatedRigSource> rigSource_;
  QFutureWatcher<std::pair<std::optional<EmulatedRigSource>, QString>> rigSimulation_;  // or why not
  bool rigConnecting_ = false;  // Connect given for the emulated rig; start it when up
  std::unique_ptr<EmulatedVlp16> emulated_;
  std::unique_ptr<EmulatedHokuyo> emulatedHokuyo_;
  int liveLayer_ = -1;
  QString lastBag_;
  QString suggested_;  // the default bag the dock was last given
};

}  // namespace traverse::gui
