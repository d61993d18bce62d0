#pragma once
// Drawing without a display (docs/figures.md, "How it is drawn"): an OSMesa
// core-profile context on our own RGBA buffer, made current, and a vtkGenericOpenGLRenderWindow
// that VTK draws into, told the context is current and owned here. No X server, no DISPLAY.
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkSmartPointer.h>

#include <filesystem>
#include <memory>
#include <vector>

class vtkImageData;

namespace fracviz::render {

class OffscreenContext {
 public:
  // Throws std::runtime_error naming the reason where OSMesa cannot give a context of this size.
  OffscreenContext(int width, int height);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  vtkGenericOpenGLRenderWindow* window() const { return window_; }
  int width() const { return width_; }
  int height() const { return height_; }

  // Renders the window and returns its pixels (RGB, 8 bit, bottom row first as VTK keeps images).
  vtkSmartPointer<vtkImageData> capture();
  // Renders and writes a PNG: under a temporary name, renamed when complete.
  void writePng(const std::filesystem::path& file);

 private:
  struct Mesa;
  int width_, height_;
  std::unique_ptr<Mesa> mesa_;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
};

}  // namespace fracviz::render
