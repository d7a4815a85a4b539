#include "zooFanCompositor.h"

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
in vec2 depthIn;
out vec3 meanColor;
out vec2 extinctionThickness;
void main()
{
  meanColor = colorIn;
  extinctionThickness = depthIn;
  gl_Position = vertexClip;
}
)";

// alpha = 1 - exp(-u v), by its series where exp would cancel.
const char* const FragmentShader = R"(//VTK::System::Dec
//VTK::Output::Dec
in vec3 meanColor;
in vec2 extinctionThickness;
uniform sampler2D opaqueDepth;
uniform int useOpaqueDepth;
uniform vec2 viewportSize;
void main()
{
  if (useOpaqueDepth == 1 && gl_FragCoord.z > texture(opaqueDepth, gl_FragCoord.xy / viewportSize).r)
  {
    discard;
  }
  float x = max(extinctionThickness.x * extinctionThickness.y, 0.0);
  float alpha = x < 1e-3 ? x * (1.0 - x * (0.5 - x / 6.0)) : 1.0 - exp(-x);
  gl_FragData[0] = vec4(meanColor * alpha, alpha);
}
)";
}

FanCompositor::FanCompositor() = default;
FanCompositor::~FanCompositor() = default;

bool FanCompositor::Begin(vtkOpenGLRenderWindow* window, int width, int height,
  const float* opaqueDepth, std::string& error)
{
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
  this->Array->AddAttributeArray(this->Program, this->Buffer, "depthIn",
    static_cast<int>(offsetof(FanVertex, Extinction)), stride, VTK_FLOAT, 2, false);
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
  this->Program = nullptr;
  this->Populated = false;
}
}
