/**
 * @class   vtkZooOSMesaRenderWindow
 * @brief   A render window that draws through OSMesa and needs no X server.
 *
 * Debian's VTK is built for X only. This window drives it headless: it creates an OSMesa
 * core-profile context (3.2, llvmpipe), hands it to vtkGenericOpenGLRenderWindow and accepts the
 * one GLEW result that only means "no X display" (GLEW_ERROR_NO_GLX_DISPLAY after the context part
 * of glewInit has succeeded).
 *
 * OSMesa can only serve VTK when its gl* symbols come first in the process's lookup order and when
 * glXGetProcAddress is answered by OSMesa; both are the job of the ZooVolumeOSMesaPreload library:
 * C++ programs link it first (CMake: zoovolume_link_osmesa_first), Python calls
 * zoovolume.use_osmesa() before importing vtk. When that was not done, or the context cannot be
 * made, the window reports an error saying exactly what is wrong and renders nothing, rather than
 * returning a silently black image. GetContextError() returns the same text.
 *
 * @sa vtkGenericOpenGLRenderWindow
 */

#ifndef vtkZooOSMesaRenderWindow_h
#define vtkZooOSMesaRenderWindow_h

#include "vtkGenericOpenGLRenderWindow.h"
#include "vtkZooVolumeRenderingModule.h" // For export macro

#include <memory> // For std::unique_ptr
#include <string> // For std::string

class VTKZOOVOLUMERENDERING_EXPORT vtkZooOSMesaRenderWindow : public vtkGenericOpenGLRenderWindow
{
public:
  static vtkZooOSMesaRenderWindow* New();
  vtkTypeMacro(vtkZooOSMesaRenderWindow, vtkGenericOpenGLRenderWindow);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Checks, without creating a context, that this process can use OSMesa with VTK: libOSMesa is
   * loaded, its gl* entry points are the ones VTK will call, and glXGetProcAddressARB is answered
   * by the preload library. Returns an empty string when all is well, else the reason.
   */
  static std::string CheckEntryPoints();

  /**
   * Creates the OSMesa context if needed and makes it current. Returns false (and reports the
   * reason once as an error) when that is impossible.
   */
  bool InitializeContext();

  /**
   * The reason the last context creation failed, or an empty string.
   */
  const char* GetContextError();

  /**
   * The GL_RENDERER string of the context (empty before the first render).
   */
  const char* GetRendererString();

  void Initialize() override;
  void Render() override;
  void MakeCurrent() override;
  bool IsCurrent() override;
  void ReleaseCurrent() override;
  int SupportsOpenGL() override;
  void Finalize() override;
  void* GetGenericContext() override;
  void SetSize(int width, int height) override;
  using vtkGenericOpenGLRenderWindow::SetSize;

protected:
  vtkZooOSMesaRenderWindow();
  ~vtkZooOSMesaRenderWindow() override;

  void OpenGLInitContext() override;

private:
  vtkZooOSMesaRenderWindow(const vtkZooOSMesaRenderWindow&) = delete;
  void operator=(const vtkZooOSMesaRenderWindow&) = delete;

  void ReportContextError(const std::string& message);

  struct vtkInternals;
  std::unique_ptr<vtkInternals> Internals;
};

#endif
