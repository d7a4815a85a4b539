#include "vtkZooOSMesaRenderWindow.h"

#include "vtkObjectFactory.h"
#include "vtkOpenGLState.h"
// VTK 9.1 and 9.2 load GL through GLEW; later versions through glad (and need no GLEW fix-up).
#if __has_include("vtk_glad.h")
#include "vtk_glad.h"
#else
#include "vtk_glew.h"
#endif

// GLEW's header leaves GLAPI undefined; osmesa.h (read here for its types and constants only)
// needs it.
#ifndef GLAPI
#define GLAPI extern
#endif
#ifndef GLAPIENTRY
#define GLAPIENTRY
#endif
#include <GL/osmesa.h>
#include <dlfcn.h>

#include <sstream>
#include <vector>

vtkStandardNewMacro(vtkZooOSMesaRenderWindow);

namespace
{
// OSMesa's entry points, found at run time in the global scope: the preload library brought them
// there, and linking libOSMesa here would not guarantee the order that matters.
using CreateContextAttribsFn = OSMesaContext (*)(const int*, OSMesaContext);
using DestroyContextFn = void (*)(OSMesaContext);
using MakeCurrentFn = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
using GetCurrentContextFn = OSMesaContext (*)();

std::string LibraryOf(const void* address)
{
  Dl_info info;
  if (address && dladdr(address, &info) && info.dli_fname)
  {
    return info.dli_fname;
  }
  return "(unknown)";
}

const void* LibraryBaseOf(const void* address)
{
  Dl_info info;
  if (address && dladdr(address, &info))
  {
    return info.dli_fbase;
  }
  return nullptr;
}
}

struct vtkZooOSMesaRenderWindow::vtkInternals
{
  CreateContextAttribsFn CreateContextAttribs = nullptr;
  DestroyContextFn DestroyContext = nullptr;
  MakeCurrentFn MakeContextCurrent = nullptr;
  GetCurrentContextFn GetCurrentContext = nullptr;

  OSMesaContext Context = nullptr;
  std::vector<unsigned char> Buffer; // the context's default framebuffer (RGBA8)
  int BufferSize[2] = { 0, 0 };
  std::string Error;
  bool ErrorReported = false;
  std::string Renderer;
};

//------------------------------------------------------------------------------
vtkZooOSMesaRenderWindow::vtkZooOSMesaRenderWindow()
  : Internals(new vtkInternals)
{
  this->SetOwnContext(0);
  this->SetReadyForRendering(true);
  this->SetShowWindow(false);
  this->SetSize(300, 300);
}

//------------------------------------------------------------------------------
vtkZooOSMesaRenderWindow::~vtkZooOSMesaRenderWindow()
{
  this->Finalize();
}

//------------------------------------------------------------------------------
std::string vtkZooOSMesaRenderWindow::CheckEntryPoints()
{
  const char* howTo = "C++ programs must link ZooVolumeOSMesaPreload and libOSMesa before any VTK "
                      "library (CMake: zoovolume_link_osmesa_first(<target>)); Python must call "
                      "zoovolume.use_osmesa() before importing vtk";
  void* create = dlsym(RTLD_DEFAULT, "OSMesaCreateContextAttribs");
  if (!create)
  {
    return std::string("libOSMesa is not loaded in this process: ") + howTo;
  }
  void* marker = dlsym(RTLD_DEFAULT, "zooOSMesaPreloadActive");
  if (!marker)
  {
    return std::string("the ZooVolumeOSMesaPreload library is not loaded: ") + howTo;
  }
  void* glGetStringAddress = dlsym(RTLD_DEFAULT, "glGetString");
  if (LibraryBaseOf(glGetStringAddress) != LibraryBaseOf(create))
  {
    return "OpenGL entry points resolve to " + LibraryOf(glGetStringAddress) + ", not to " +
      LibraryOf(create) + ", so VTK's GL calls would not reach the OSMesa context (it would render "
                          "black): " +
      howTo;
  }
  void* getProc = dlsym(RTLD_DEFAULT, "glXGetProcAddressARB");
  if (LibraryBaseOf(getProc) != LibraryBaseOf(marker))
  {
    return "glXGetProcAddressARB resolves to " + LibraryOf(getProc) + ", not to " +
      LibraryOf(marker) + ", so GLEW would load GLX entry points: " + howTo;
  }
  return std::string();
}

//------------------------------------------------------------------------------
void vtkZooOSMesaRenderWindow::ReportContextError(const std::string& message)
{
  this->Internals->Error = message;
  if (!this->Internals->ErrorReported)
  {
    // Reported once: Render() is called every frame and the cause does not change.
    this->Internals->ErrorReported = true;
    vtkErrorMacro(<< "Cannot render through OSMesa: " << message);
  }
}

//------------------------------------------------------------------------------
bool vtkZooOSMesaRenderWindow::InitializeContext()
{
  vtkInternals& in = *this->Internals;
  if (!in.Context)
  {
    std::string problem = CheckEntryPoints();
    if (!problem.empty())
    {
      this->ReportContextError(problem);
      return false;
    }
    in.CreateContextAttribs = reinterpret_cast<CreateContextAttribsFn>(
      dlsym(RTLD_DEFAULT, "OSMesaCreateContextAttribs"));
    in.DestroyContext =
      reinterpret_cast<DestroyContextFn>(dlsym(RTLD_DEFAULT, "OSMesaDestroyContext"));
    in.MakeContextCurrent =
      reinterpret_cast<MakeCurrentFn>(dlsym(RTLD_DEFAULT, "OSMesaMakeCurrent"));
    in.GetCurrentContext =
      reinterpret_cast<GetCurrentContextFn>(dlsym(RTLD_DEFAULT, "OSMesaGetCurrentContext"));
    if (!in.DestroyContext || !in.MakeContextCurrent || !in.GetCurrentContext)
    {
      this->ReportContextError("libOSMesa lacks OSMesaMakeCurrent/OSMesaDestroyContext/"
                               "OSMesaGetCurrentContext");
      return false;
    }
    const int attributes[] = { OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
      OSMESA_STENCIL_BITS, 8, OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
      OSMESA_CONTEXT_MINOR_VERSION, 2, 0 };
    in.Context = in.CreateContextAttribs(attributes, nullptr);
    if (!in.Context)
    {
      this->ReportContextError("OSMesaCreateContextAttribs could not create an OpenGL 3.2 core "
                               "profile context");
      return false;
    }
    in.BufferSize[0] = in.BufferSize[1] = 0;
  }

  const int width = this->Size[0] > 0 ? this->Size[0] : 1;
  const int height = this->Size[1] > 0 ? this->Size[1] : 1;
  if (in.GetCurrentContext() == in.Context && in.BufferSize[0] == width &&
    in.BufferSize[1] == height)
  {
    return true;
  }
  in.Buffer.resize(static_cast<size_t>(width) * height * 4);
  if (!in.MakeContextCurrent(in.Context, in.Buffer.data(), GL_UNSIGNED_BYTE, width, height))
  {
    this->ReportContextError("OSMesaMakeCurrent failed");
    return false;
  }
  in.BufferSize[0] = width;
  in.BufferSize[1] = height;
  this->Mapped = 1;
  this->SetIsCurrent(true);
  if (in.Renderer.empty())
  {
    const GLubyte* renderer = glGetString(GL_RENDERER);
    if (!renderer)
    {
      this->ReportContextError("glGetString(GL_RENDERER) returned nothing on the OSMesa context");
      return false;
    }
    in.Renderer = reinterpret_cast<const char*>(renderer);
  }
  return true;
}

//------------------------------------------------------------------------------
const char* vtkZooOSMesaRenderWindow::GetContextError()
{
  return this->Internals->Error.c_str();
}

//------------------------------------------------------------------------------
const char* vtkZooOSMesaRenderWindow::GetRendererString()
{
  return this->Internals->Renderer.c_str();
}

//------------------------------------------------------------------------------
void vtkZooOSMesaRenderWindow::Initialize()
{
  if (this->InitializeContext() && !this->Initialized)
  {
    this->OpenGLInit();
  }
}

//------------------------------------------------------------------------------
void vtkZooOSMesaRenderWindow::Render()
{
  if (!this->InitializeContext())
  {
    return;
  }
  this->Superclass::Render();
}

//------------------------------------------------------------------------------
void vtkZooOSMesaRenderWindow::MakeCurrent()
{
  if (this->Internals->Context || this->Internals->Error.empty())
  {
    this->InitializeContext();
  }
}

//------------------------------------------------------------------------------
bool vtkZooOSMesaRenderWindow::IsCurrent()
{
  const vtkInternals& in = *this->Internals;
  return in.Context && in.GetCurrentContext && in.GetCurrentContext() == in.Context;
}

//------------------------------------------------------------------------------
void vtkZooOSMesaRenderWindow::ReleaseCurrent()
{
  vtkInternals& in = *this->Internals;
  if (this->IsCurrent())
  {
    in.MakeContextCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    in.BufferSize[0] = in.BufferSize[1] = 0;
  }
}

//------------------------------------------------------------------------------
int vtkZooOSMesaRenderWindow::SupportsOpenGL()
{
  return this->InitializeContext() ? 1 : 0;
}

//------------------------------------------------------------------------------
void vtkZooOSMesaRenderWindow::Finalize()
{
  vtkInternals& in = *this->Internals;
  if (!in.Context)
  {
    return;
  }
  if (this->InitializeContext())
  {
    this->ReleaseGraphicsResources(this);
  }
  if (in.GetCurrentContext() == in.Context)
  {
    in.MakeContextCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
  }
  in.DestroyContext(in.Context);
  in.Context = nullptr;
  in.BufferSize[0] = in.BufferSize[1] = 0;
  this->Initialized = false;
  this->Mapped = 0;
}

//------------------------------------------------------------------------------
void* vtkZooOSMesaRenderWindow::GetGenericContext()
{
  return this->Internals->Context;
}

//------------------------------------------------------------------------------
void vtkZooOSMesaRenderWindow::SetSize(int width, int height)
{
  if (this->Size[0] == width && this->Size[1] == height)
  {
    return;
  }
  this->Superclass::SetSize(width, height);
  // The OSMesa buffer follows at the next MakeCurrent; VTK resizes its own framebuffers.
  this->Internals->BufferSize[0] = this->Internals->BufferSize[1] = 0;
}

//------------------------------------------------------------------------------
void vtkZooOSMesaRenderWindow::OpenGLInitContext()
{
#ifdef GLEW_OK
  if (!this->Initialized)
  {
    this->ContextCreationTime.Modified();
    GLenum result = glewInit();
    // Debian's GLEW is the GLX flavour: with no X display it ends with GLEW_ERROR_NO_GLX_DISPLAY
    // after its context part (the GL entry points VTK needs) has succeeded.
    if (result != GLEW_OK && result != GLEW_ERROR_NO_GLX_DISPLAY)
    {
      std::ostringstream message;
      message << "glewInit failed: " << reinterpret_cast<const char*>(glewGetErrorString(result));
      this->ReportContextError(message.str());
      return;
    }
    if (!GLEW_VERSION_3_2)
    {
      this->ReportContextError("the OSMesa context does not offer OpenGL 3.2 (renderer: " +
        this->Internals->Renderer + ")");
      return;
    }
    this->GlewInitValid = true;
    this->Initialized = true;
    GLfloat lineWidthRange[2] = { 1.0f, 1.0f };
    glGetFloatv(GL_ALIASED_LINE_WIDTH_RANGE, lineWidthRange);
    this->MaximumHardwareLineWidth = glGetError() == GL_NO_ERROR ? lineWidthRange[1] : 1.0f;
    return;
  }
#endif
  this->Superclass::OpenGLInitContext();
}

//------------------------------------------------------------------------------
void vtkZooOSMesaRenderWindow::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Context: " << this->Internals->Context << "\n";
  os << indent << "Renderer: " << this->Internals->Renderer << "\n";
  os << indent << "ContextError: " << this->Internals->Error << "\n";
}
