#include "zooFanCompositor.h"

#include "zooSegmentIntegral.h"

#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLError.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

#include <cstddef>

namespace zoo
{
namespace
{
const char* const VertexShader = R"(//VTK::System::Dec
in vec4 vertexClip;
in vec3 colorIn;
in vec4 frontPlaneIn;
in vec4 backPlaneIn;
in vec4 frontScalarIn;
in vec4 backScalarIn;
out vec3 meanColor;
flat out vec4 frontPlane;
flat out vec4 backPlane;
flat out vec4 frontScalar;
flat out vec4 backScalar;
void main()
{
  meanColor = colorIn;
  frontPlane = frontPlaneIn;
  backPlane = backPlaneIn;
  frontScalar = frontScalarIn;
  backScalar = backScalarIn;
  gl_Position = vertexClip;
}
)";

// The transfer function's nodes, one texel each: value, antiderivative of the extinction from
// the first node, extinction. Beyond the ends the extinction is constant.
const char* const FragmentShader = R"(//VTK::System::Dec
//VTK::Output::Dec
in vec3 meanColor;
flat in vec4 frontPlane;
flat in vec4 backPlane;
flat in vec4 frontScalar;
flat in vec4 backScalar;
uniform mat4 ndcToWorld;
uniform vec2 viewportSize;
uniform sampler2D opaqueDepth;
uniform int useOpaqueDepth;
uniform sampler2D transferNodes;
uniform int nodeCount;

vec4 node(int k) { return texelFetch(transferNodes, ivec2(k, 0), 0); }

// The node interval holding s: -1 before the first node, nodeCount - 1 after the last.
int interval(float s)
{
  if (s < node(0).x) return -1;
  if (s >= node(nodeCount - 1).x) return nodeCount - 1;
  int lo = 0;
  int hi = nodeCount - 1;
  while (hi - lo > 1)
  {
    int mid = (lo + hi) / 2;
    if (node(mid).x <= s) lo = mid; else hi = mid;
  }
  return lo;
}

float extinctionAt(float s, int i)
{
  if (i < 0) return node(0).z;
  if (i >= nodeCount - 1) return node(nodeCount - 1).z;
  vec4 a = node(i);
  vec4 b = node(i + 1);
  return a.z + (b.z - a.z) * (s - a.x) / (b.x - a.x);
}

float antiderivative(float s, int i)
{
  if (i < 0) { vec4 a = node(0); return a.z * (s - a.x); }
  vec4 a = node(i);
  if (i >= nodeCount - 1) return a.y + a.z * (s - a.x);
  vec4 b = node(i + 1);
  float u = s - a.x;
  return a.y + u * (a.z + 0.5 * u * (b.z - a.z) / (b.x - a.x));
}

// The mean extinction between scalars sf and sb (linear along the segment).
float meanExtinction(float sf, float sb)
{
  int i = interval(sf);
  int j = interval(sb);
  if (i == j) return extinctionAt(0.5 * (sf + sb), i);
  return (antiderivative(sb, j) - antiderivative(sf, i)) / (sb - sf);
}

vec3 unproject(vec2 ndc, float z)
{
  vec4 p = ndcToWorld * vec4(ndc, z, 1.0);
  return p.xyz / p.w;
}

void main()
{
  vec2 ndc = 2.0 * gl_FragCoord.xy / viewportSize - 1.0;
  vec3 origin = unproject(ndc, -1.0);
  vec3 dir = unproject(ndc, 1.0) - origin;
  // Ray parameters of the two planes; 0 is the near plane, 1 the far plane.
  float tf = max((frontPlane.w - dot(frontPlane.xyz, origin)) / dot(frontPlane.xyz, dir), 0.0);
  float tb = (backPlane.w - dot(backPlane.xyz, origin)) / dot(backPlane.xyz, dir);
  float sf = dot(frontScalar.xyz, origin + tf * dir) + frontScalar.w;
  float sb = dot(backScalar.xyz, origin + tb * dir) + backScalar.w;
  if (useOpaqueDepth == 1)
  {
    float z = texture(opaqueDepth, gl_FragCoord.xy / viewportSize).r;
    if (z < 1.0)
    {
      float to = dot(unproject(ndc, 2.0 * z - 1.0) - origin, dir) / dot(dir, dir);
      if (to <= tf) discard;
      if (to < tb)
      {
        sb = sf + (sb - sf) * (to - tf) / (tb - tf);
        tb = to;
      }
    }
  }
  float depth = max(tb - tf, 0.0) * length(dir) * max(meanExtinction(sf, sb), 0.0);
  float alpha = depth < 1e-3 ? depth * (1.0 - depth * (0.5 - depth / 6.0)) : 1.0 - exp(-depth);
  gl_FragData[0] = vec4(meanColor * alpha, alpha);
}
)";
}

FanCompositor::FanCompositor() = default;
FanCompositor::~FanCompositor() = default;

bool FanCompositor::Begin(vtkOpenGLRenderWindow* window, int width, int height,
  const Frame& frame, std::string& error)
{
  const float* opaqueDepth = frame.OpaqueDepth;
  this->Window = window;
  window->MakeCurrent();
  vtkOpenGLState* state = window->GetState();
  state->PushFramebufferBindings();
  if (this->Framebuffer->GetContext() != window)
  {
    this->Framebuffer->SetContext(window);
    this->Populated = false;
  }
  if (!this->Populated)
  {
    if (!this->Framebuffer->PopulateFramebuffer(width, height, true, 1, VTK_FLOAT, false, 0, 0))
    {
      state->PopFramebufferBindings();
      error = "the OpenGL context cannot make a float framebuffer";
      return false;
    }
    this->Populated = true;
  }
  else if (this->Size[0] != width || this->Size[1] != height)
  {
    this->Framebuffer->Resize(width, height);
  }
  this->Size[0] = width;
  this->Size[1] = height;
  this->Framebuffer->Bind();
  this->Framebuffer->ActivateDrawBuffer(0);
  state->vtkglViewport(0, 0, width, height);
  state->vtkglDisable(GL_SCISSOR_TEST);
  state->vtkglClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  state->vtkglClear(GL_COLOR_BUFFER_BIT);

  this->Program = window->GetShaderCache()->ReadyShaderProgram(VertexShader, FragmentShader, "");
  if (!this->Program)
  {
    state->PopFramebufferBindings();
    error = "the fan shaders do not compile in this OpenGL context";
    return false;
  }
  this->HaveDepth = opaqueDepth != nullptr;
  if (this->HaveDepth)
  {
    this->Depth->SetContext(window);
    this->Depth->SetMinificationFilter(vtkTextureObject::Nearest);
    this->Depth->SetMagnificationFilter(vtkTextureObject::Nearest);
    this->Depth->Create2DFromRaw(width, height, 1, VTK_FLOAT, const_cast<float*>(opaqueDepth));
    this->Depth->Activate();
    this->Program->SetUniformi("opaqueDepth", this->Depth->GetTextureUnit());
  }
  this->Program->SetUniformi("useOpaqueDepth", this->HaveDepth ? 1 : 0);
  // The nodes: value, antiderivative of the extinction, extinction.
  const LinearTransferFunction& tf = *frame.TransferFunction;
  const std::size_t n = tf.Values.size();
  std::vector<float> nodes(4 * n, 0.0f);
  double integral = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    if (i > 0)
    {
      integral += 0.5 * (tf.Extinction[i - 1] + tf.Extinction[i]) * (tf.Values[i] - tf.Values[i - 1]);
    }
    nodes[4 * i] = static_cast<float>(tf.Values[i]);
    nodes[4 * i + 1] = static_cast<float>(integral);
    nodes[4 * i + 2] = static_cast<float>(tf.Extinction[i]);
  }
  this->Nodes->SetContext(window);
  this->Nodes->SetMinificationFilter(vtkTextureObject::Nearest);
  this->Nodes->SetMagnificationFilter(vtkTextureObject::Nearest);
  this->Nodes->Create2DFromRaw(static_cast<unsigned int>(n), 1, 4, VTK_FLOAT, nodes.data());
  this->Nodes->Activate();
  this->Program->SetUniformi("transferNodes", this->Nodes->GetTextureUnit());
  this->Program->SetUniformi("nodeCount", static_cast<int>(n));
  float matrix[16];
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      matrix[4 * c + r] = static_cast<float>(frame.NdcToWorld[4 * r + c]);
    }
  }
  // Column-major, as glUniformMatrix4fv (which SetUniformMatrix4x4 calls as it is) expects.
  this->Program->SetUniformMatrix4x4("ndcToWorld", matrix);
  const float viewport[2] = { static_cast<float>(width), static_cast<float>(height) };
  this->Program->SetUniform2f("viewportSize", viewport);

  this->Buffer->SetType(vtkOpenGLBufferObject::ArrayBuffer);
  const std::vector<FanVertex> none(1);
  this->Buffer->Upload(none, vtkOpenGLBufferObject::ArrayBuffer);
  // The attribute layout is recorded in the vertex array object, which AddAttributeArray
  // creates on first use; it must be bound again before each draw.
  this->Array->ShaderProgramChanged();
  this->Array->Bind();
  const std::size_t stride = sizeof(FanVertex);
  this->Array->AddAttributeArray(this->Program, this->Buffer, "vertexClip",
    static_cast<int>(offsetof(FanVertex, Clip)), stride, VTK_FLOAT, 4, false);
  this->Array->AddAttributeArray(this->Program, this->Buffer, "colorIn",
    static_cast<int>(offsetof(FanVertex, Color)), stride, VTK_FLOAT, 3, false);
  this->Array->AddAttributeArray(this->Program, this->Buffer, "frontPlaneIn",
    static_cast<int>(offsetof(FanVertex, FrontPlane)), stride, VTK_FLOAT, 4, false);
  this->Array->AddAttributeArray(this->Program, this->Buffer, "backPlaneIn",
    static_cast<int>(offsetof(FanVertex, BackPlane)), stride, VTK_FLOAT, 4, false);
  this->Array->AddAttributeArray(this->Program, this->Buffer, "frontScalarIn",
    static_cast<int>(offsetof(FanVertex, FrontScalar)), stride, VTK_FLOAT, 4, false);
  this->Array->AddAttributeArray(this->Program, this->Buffer, "backScalarIn",
    static_cast<int>(offsetof(FanVertex, BackScalar)), stride, VTK_FLOAT, 4, false);
  return true;
}

void FanCompositor::Draw(const std::vector<FanVertex>& vertices)
{
  if (vertices.empty() || !this->Window)
  {
    return;
  }
  vtkOpenGLState* state = this->Window->GetState();
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable cull(state, GL_CULL_FACE);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(state);
  state->vtkglEnable(GL_BLEND);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDisable(GL_CULL_FACE);
  state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  this->Buffer->Upload(vertices, vtkOpenGLBufferObject::ArrayBuffer);
  this->Array->Bind();
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices.size()));
  // A software OpenGL (llvmpipe) keeps every block's vertices until it rasterizes the frame;
  // flushing after each block bounds that memory to a few blocks.
  glFlush();
}

void FanCompositor::End(std::vector<double>& rgba)
{
  if (!this->Window)
  {
    return;
  }
  const int w = this->Size[0], h = this->Size[1];
  std::vector<float> pixels(static_cast<std::size_t>(w) * h * 4);
  this->Framebuffer->ActivateReadBuffer(0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, pixels.data());
  rgba.assign(pixels.begin(), pixels.end());
  this->Array->Release();
  this->Nodes->Deactivate();
  if (this->HaveDepth)
  {
    this->Depth->Deactivate();
  }
  this->Window->GetState()->PopFramebufferBindings();
  this->Window = nullptr;
}

void FanCompositor::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Framebuffer->ReleaseGraphicsResources(window);
  this->Buffer->ReleaseGraphicsResources();
  this->Array->ReleaseGraphicsResources();
  this->Depth->ReleaseGraphicsResources(window);
  this->Nodes->ReleaseGraphicsResources(window);
  this->Program = nullptr;
  this->Populated = false;
}
}
