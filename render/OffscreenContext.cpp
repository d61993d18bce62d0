#include "render/OffscreenContext.hpp"

#include "results/AtomicFile.hpp"

#include <GL/osmesa.h>
#include <dlfcn.h>
#include <vtkAutoInit.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkOutputWindow.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <stdexcept>
#include <string>
#include <system_error>

// VTK draws through GLEW (Debian's libGLEW 2.2, built for GLX). Two symbols of the executable,
// exported by the render target's link options, point GLEW at OSMesa instead of an X server:
// - glXGetProcAddressARB, through which GLEW loads every GL entry point, forwards to OSMesa;
// - glewInit, which VTK calls once per context, calls libGLEW's own and accepts its GLX errors:
//   GLEW sets up the GL entry points and version flags first and only then looks for a GLX
//   display, which does not exist here (GLEW_ERROR_GLX_VERSION_11_ONLY = 3,
//   GLEW_ERROR_NO_GLX_DISPLAY = 4). GL errors (1, 2) are passed on.
// libOSMesa is linked before VTK so that OSMesa's GL 1.1 symbols win over libGL's.
extern "C" {
__attribute__((visibility("default"))) void (*glXGetProcAddressARB(const unsigned char* name))() {
  return OSMesaGetProcAddress(reinterpret_cast<const char*>(name));
}
__attribute__((visibility("default"))) unsigned int glewInit() {
  using GlewInit = unsigned int (*)();
  static const auto libraryGlewInit = reinterpret_cast<GlewInit>(::dlsym(RTLD_NEXT, "glewInit"));
  if (!libraryGlewInit) return 1;  // GLEW_ERROR_NO_GL_VERSION: VTK reports that GLEW failed
  const unsigned int result = libraryGlewInit();
  return result == 3 || result == 4 ? 0 : result;
}
}

#ifdef FRACVIZ_LEAK_CHECKED
// Built with LeakSanitizer (the sanitize preset): Mesa's OSMesa (Debian 12, libOSMesa.so.8) keeps
// blocks it allocates in OSMesaMakeCurrent after OSMesaDestroyContext (27 blocks, 2.6 kB over the
// render tests, with libOSMesa as the only frame under malloc). Only that library is suppressed:
// a leak of ours (VTK objects, our buffers) has our frames and is still reported. Defined here, in
// every program that draws, so that fracviz itself exits cleanly under the sanitizers.
extern "C" __attribute__((visibility("default"))) const char* __lsan_default_suppressions() {
  return "leak:libOSMesa.so\n";
}
#endif

// The object factories of the modules that draw (vtk_module_autoinit would only reach the
// translation units of this target; here they are registered once for every user).
VTK_MODULE_INIT(vtkRenderingOpenGL2)
VTK_MODULE_INIT(vtkRenderingContextOpenGL2)
VTK_MODULE_INIT(vtkRenderingFreeType)
VTK_MODULE_INIT(vtkInteractionStyle)

namespace fracviz::render {

struct OffscreenContext::Mesa {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;
};

OffscreenContext::OffscreenContext(int width, int height)
    : width_(width), height_(height), mesa_(std::make_unique<Mesa>()) {
  if (width < 16 || height < 16 || width > 8192 || height > 8192)
    throw std::runtime_error("image size " + std::to_string(width) + "x" + std::to_string(height) +
                             " is outside 16..8192 pixels");
  const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                            OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                            OSMESA_CONTEXT_MINOR_VERSION, 2, 0};
  mesa_->context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!mesa_->context)
    throw std::runtime_error("OSMesa could not create an OpenGL 3.2 core-profile context "
                             "(libosmesa6 with the llvmpipe driver is needed)");
  mesa_->buffer.assign(static_cast<std::size_t>(width) * height * 4, 0);
  if (!OSMesaMakeCurrent(mesa_->context, mesa_->buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(mesa_->context);
    throw std::runtime_error("OSMesa could not make its context current on a " + std::to_string(width) +
                             "x" + std::to_string(height) + " buffer");
  }
  vtkOutputWindow::GetInstance()->SetDisplayModeToNever();  // VTK's warnings: not on the terminal
  window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  window_->SetSize(width, height);
  window_->SetOffScreenRendering(true);
  window_->SetReadyForRendering(true);
  window_->SetIsCurrent(true);
  window_->SetOwnContext(false);
  window_->SetMultiSamples(0);
  window_->OpenGLInit();
  int major = 0, minor = 0;
  window_->GetOpenGLVersion(major, minor);
  if (major * 10 + minor < 32) {
    window_ = nullptr;
    OSMesaDestroyContext(mesa_->context);
    mesa_->context = nullptr;
    throw std::runtime_error("VTK could not draw into the OSMesa context: it sees OpenGL " + std::to_string(major) +
                             "." + std::to_string(minor) + ", and needs 3.2 or later");
  }
}

OffscreenContext::~OffscreenContext() {
  window_ = nullptr;  // VTK releases its GL resources while the context is still current
  if (mesa_->context) OSMesaDestroyContext(mesa_->context);
}

vtkSmartPointer<vtkImageData> OffscreenContext::capture() {
  window_->Render();
  auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
  grab->SetInput(window_);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();  // rendered just above
  grab->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(grab->GetOutput());
  return image;
}

void OffscreenContext::writePng(const std::filesystem::path& file) {
  auto image = capture();
  // The PNG is encoded in memory and written by AtomicFile: vtkPNGWriter opens a file by name,
  // through whatever link is there.
  auto writer = vtkSmartPointer<vtkPNGWriter>::New();
  writer->WriteToMemoryOn();
  writer->SetInputData(image);
  writer->Write();
  vtkUnsignedCharArray* png = writer->GetResult();
  if (writer->GetErrorCode() != 0 || png == nullptr)
    throw std::runtime_error("cannot write " + file.string() + ": vtkPNGWriter could not encode the image");
  AtomicFile out(file);
  out.stream().write(reinterpret_cast<const char*>(png->GetPointer(0)), static_cast<std::streamsize>(png->GetNumberOfValues()));
  out.commit();
}

}  // namespace fracviz::render
