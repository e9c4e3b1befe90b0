#pragma once
// Progress reporting and cancellation shared by the CLI (a line on stderr) and the GUI (a
// progress bar and a Cancel button).
//
// A long job takes `const Progress&`, calls report() now and then, and checks cancelled()
// between units of work; on cancel it returns Error::cancelled(). child() hands a sub-range
// of the bar to a sub-step. Thread-safety: report(), warn(), cancel() and cancelled() may be
// called from any thread; the callbacks run on the calling thread, so a GUI must marshal
// them to its UI thread.
#include <functional>
#include <memory>
#include <string>

namespace traverse {

class Progress {
 public:
  // fraction is 0..1 of the whole job; stage names what runs ("reading chunks").
  using ReportFn = std::function<void(double fraction, const std::string& stage)>;
  // A recoverable problem the user should hear about ("index missing: bag scanned").
  using WarnFn = std::function<void(const std::string& message)>;

  Progress();  // reports nowhere, never cancelled
  explicit Progress(ReportFn report, WarnFn warn = {});

  // A Progress that maps 0..1 onto [from, to] of this one and shares its cancel flag.
  Progress child(double from, double to) const;

  void report(double fraction, const std::string& stage = {}) const;
  void warn(const std::string& message) const;
  void cancel() const;
  bool cancelled() const;

  // A shared do-nothing instance for default arguments.
  static const Progress& none();

 private:
  struct Shared;
  std::shared_ptr<Shared> shared_;
  double from_ = 0.0;
  double to_ = 1.0;
};

}  // namespace traverse
