// The OpenGL half of vtkZooProjectedCellMapper's hardware projection: composites the triangle
// fans of zooCellFans.h, back to front as they come, into a float (RGBA32F) framebuffer with
// premultiplied blending (dst = src + (1 - src alpha) dst), each fragment taking
// alpha = 1 - exp(-u v) from its interpolated extinction u and thickness v, colour K alpha. A
// fragment whose front point lies behind the opaque geometry already in the window (its depth
// given as a texture) is discarded. The result is read back for the mapper's float image.
#ifndef zooFanCompositor_h
#define zooFanCompositor_h

#include "zooCellFans.h"

#include "vtkNew.h" // For vtkNew

#include <string>
#include <vector>

class vtkOpenGLBufferObject;
class vtkOpenGLFramebufferObject;
class vtkOpenGLRenderWindow;
class vtkOpenGLVertexArrayObject;
class vtkShaderProgram;
class vtkTextureObject;
class vtkWindow;

namespace zoo
{
class FanCompositor
{
public:
  FanCompositor();
  ~FanCompositor();

  // Binds a cleared float framebuffer of width x height in `window`'s context (made current)
  // and readies the program. `opaqueDepth` (width x height window depths, or null) hides what
  // lies behind it. False, with the reason in `error`, when the context cannot do it.
  bool Begin(vtkOpenGLRenderWindow* window, int width, int height, const float* opaqueDepth,
    std::string& error);
  // Draws `vertices` (three per triangle) over what is there.
  void Draw(const std::vector<FanVertex>& vertices);
  // Reads the framebuffer back (premultiplied RGBA, row 0 at the bottom) and restores the
  // window's bindings and state.
  void End(std::vector<double>& rgba);

  void ReleaseGraphicsResources(vtkWindow* window);

private:
  FanCompositor(const FanCompositor&) = delete;
  void operator=(const FanCompositor&) = delete;

  vtkOpenGLRenderWindow* Window = nullptr;
  int Size[2] = { 0, 0 };
  vtkNew<vtkOpenGLFramebufferObject> Framebuffer;
  vtkNew<vtkOpenGLBufferObject> Buffer;
  vtkNew<vtkOpenGLVertexArrayObject> Array;
  vtkNew<vtkTextureObject> Depth;
  vtkShaderProgram* Program = nullptr;
  bool HaveDepth = false;
  bool Populated = false;
};
}

#endif
