#pragma once
// Entry point of the Traverse window (`traverse [FILE...]` with no subcommand).
namespace traverse::gui {

// Creates the QApplication and the main window, opens the files named in argv[1..] (point
// cloud files or bags) and runs the event loop. Returns the application's exit code. Must be
// called once, from the main thread, before any other Qt object exists.
int runWindow(int argc, char** argv);

// Makes VTK's OpenGL surface format the default. runWindow() does it; a program that builds
// its own QApplication with a CloudView (the GUI tests) calls it before creating the app.
void useVtkSurfaceFormat();

}  // namespace traverse::gui
