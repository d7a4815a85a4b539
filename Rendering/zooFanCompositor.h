// The OpenGL half of vtkZooProjectedCellMapper's hardware projection: composites the triangle
// fans of zooCellFans.h, back to front as they come, into a float (RGBA32F) framebuffer with
// premultiplied blending (dst = src + (1 - src alpha) dst). The vertex shader widens each triangle
// by a fraction of a pixel and the fragment shader keeps the pixel centres inside its exact edges
// (FanVertex::Edges), so coverage does not depend on the rasterizer's snapping. Each fragment
// intersects its own ray with its polygon's front and back planes (exact thickness, perspective
// or parallel, clipped at the near plane and at opaque geometry already in the window, whose
// depth comes as a texture), evaluates the scalar's linear function on each, and integrates the
// segment between them: by
// default (Frame::FragmentColors) split at the transfer function's nodes, each piece's front and
// back colours weighed with Psi from a table sampled from the one integrator (zooPsiTable.h), as
// zoo::IntegrateLinearSegment does on the CPU; else the optical depth from a 2,048-texel table
// of the extinction and its antiderivative, alpha = 1 - exp(-depth), colour K alpha with K the
// mean colour integrated at the fan vertices and interpolated. The result is read back for the
// mapper's float image.
#ifndef zooFanCompositor_h
#define zooFanCompositor_h

#include "zooCellFans.h"
#include "zooImageBuffer.h"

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
struct LinearTransferFunction;

class FanCompositor
{
public:
  FanCompositor();
  ~FanCompositor();

  // What the fragments need besides the fans.
  struct Frame
  {
    const float* OpaqueDepth = nullptr; // width x height window depths, or null
    double NdcToWorld[16];              // row-major: NDC -> world minus FanSettings::Origin
    const LinearTransferFunction* TransferFunction = nullptr;
    unsigned long TransferFunctionVersion = 0; // changes whenever the transfer function does
    // Each fragment integrates its colour (the segment split at the transfer function's nodes,
    // every piece weighed with Psi from zooPsiTable.h), instead of taking the colour
    // interpolated between the fan vertices; honoured when CanIntegrateInFragments().
    bool FragmentColors = false;
  };

  // The most transfer-function nodes the fragments integrate over (the shader's arrays).
  static constexpr int MaxFragmentNodes = 64;
  static bool CanIntegrateInFragments(const LinearTransferFunction& tf);
  // Whether the last Begin() set the fragments to integrate their colours.
  bool GetFragmentColors() const { return this->FragmentColors; }

  // Binds a cleared float framebuffer of width x height in `window`'s context (made current)
  // and readies the program. False, with the reason in `error`, when the context cannot do it.
  bool Begin(vtkOpenGLRenderWindow* window, int width, int height, const Frame& frame,
    std::string& error);
  // Draws `vertices` (three per triangle) over what is there.
  void Draw(const std::vector<FanVertex>& vertices);
  // Reads the framebuffer back (premultiplied RGBA, row 0 at the bottom) and restores the
  // window's bindings and state.
  void End(ImageBuffer<double>& rgba);

  void ReleaseGraphicsResources(vtkWindow* window);

private:
  FanCompositor(const FanCompositor&) = delete;
  void BuildExtinctionTable(vtkOpenGLRenderWindow* window, const LinearTransferFunction& tf);
  void operator=(const FanCompositor&) = delete;

  vtkOpenGLRenderWindow* Window = nullptr;
  int Size[2] = { 0, 0 };
  vtkNew<vtkOpenGLFramebufferObject> Framebuffer;
  vtkNew<vtkOpenGLBufferObject> Buffer;
  vtkNew<vtkOpenGLVertexArrayObject> Array;
  vtkNew<vtkTextureObject> Depth;
  vtkNew<vtkTextureObject> ExtinctionTable;
  vtkNew<vtkTextureObject> PsiTable;
  bool FragmentColors = false;
  unsigned long TableVersion = 0;
  float TableRange[4] = { 0, 1, 1, 0 }; // lo, hi, texels, antiderivative at hi
  float TableEnds[2] = { 0, 0 };         // extinction at lo and at hi
  vtkShaderProgram* Program = nullptr;
  bool HaveDepth = false;
  unsigned long Draws = 0;
  bool Populated = false;
};
}

#endif
