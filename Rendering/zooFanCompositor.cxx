#include "zooFanCompositor.h"
#include "zooPsiTable.h"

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
#include <iomanip>
#include <sstream>
#include <string>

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
in vec3 edge0In;
in vec3 edge1In;
in vec3 edge2In;
uniform vec2 viewportSize;
out vec3 meanColor;
flat out vec4 frontPlane;
flat out vec4 backPlane;
flat out vec4 frontScalar;
flat out vec4 backScalar;
flat out vec3 edge0;
flat out vec3 edge1;
flat out vec3 edge2;
// How far (pixels) each edge moves out, so that the rasterizer's snapped triangle still holds
// every pixel centre the exact edges hold, and the most a corner moves (at a needle's tip).
const float WIDEN = 1.0 / 64.0;
const float WIDEN_LIMIT = 2.0;
void main()
{
  meanColor = colorIn;
  frontPlane = frontPlaneIn;
  backPlane = backPlaneIn;
  frontScalar = frontScalarIn;
  backScalar = backScalarIn;
  edge0 = edge0In;
  edge1 = edge1In;
  edge2 = edge2In;
  // The triangle widened: corner k (three vertices per triangle, in order) moves to where the
  // two edges through it (not edge k), each moved out by WIDEN, meet.
  int corner = gl_VertexID % 3;
  vec3 ei = corner == 0 ? edge1In : edge0In;
  vec3 ej = corner == 2 ? edge1In : edge2In;
  float det = ei.x * ej.y - ei.y * ej.x;
  vec2 shift = vec2(0.0);
  if (det != 0.0)
  {
    shift = WIDEN * vec2(ei.y - ej.y, ej.x - ei.x) / det;
    float reach = length(shift);
    if (reach > WIDEN_LIMIT)
    {
      shift *= WIDEN_LIMIT / reach;
    }
  }
  gl_Position = vertexClip;
  gl_Position.xy += shift * (2.0 / viewportSize) * vertexClip.w;
}
)";

// The extinction comes from a table over the transfer function's node range [lo, hi]: texel k
// holds its antiderivative T and the extinction itself at lo + k (hi - lo) / (n - 1), linearly
// filtered; beyond the range the extinction is constant.
const char* const FragmentShader = R"(//VTK::System::Dec
//VTK::Output::Dec
in vec3 meanColor;
flat in vec4 frontPlane;
flat in vec4 backPlane;
flat in vec4 frontScalar;
flat in vec4 backScalar;
flat in vec3 edge0;
flat in vec3 edge1;
flat in vec3 edge2;
uniform mat4 ndcToWorld;
uniform vec2 viewportSize;
// The points of the near and far planes seen at a window position are affine in it:
// near(ndc) = nearAt0 + ndc.x nearPerX + ndc.y nearPerY, likewise far.
uniform vec3 nearAt0;
uniform vec3 nearPerX;
uniform vec3 nearPerY;
uniform vec3 farAt0;
uniform vec3 farPerX;
uniform vec3 farPerY;
uniform sampler2D opaqueDepth;
uniform int useOpaqueDepth;
uniform sampler2D extinctionTable;
uniform vec4 tableRange; // lo, hi, texels, T(hi)
uniform vec2 tableEnds;  // extinction at lo and at hi
// Fragment colours (fragmentColors == 1): the transfer function's nodes (value; colour and
// extinction) and the Psi table of zooPsiTable.h.
const int MAX_NODES = 64; // FanCompositor::MaxFragmentNodes
uniform int fragmentColors;
uniform int nodeCount;
uniform float nodeValue[MAX_NODES];
uniform vec4 nodeColorTau[MAX_NODES];
uniform sampler2D psiTable;
uniform float psiTexels;

vec2 lookUp(float s)
{
  float u = (clamp(s, tableRange.x, tableRange.y) - tableRange.x) / (tableRange.y - tableRange.x);
  return texture(extinctionTable, vec2((u * (tableRange.z - 1.0) + 0.5) / tableRange.z, 0.5)).rg;
}

// The antiderivative of the extinction, continued linearly beyond the range.
float antiderivative(float s)
{
  if (s < tableRange.x) return tableEnds.x * (s - tableRange.x);
  if (s > tableRange.y) return tableRange.w + tableEnds.y * (s - tableRange.y);
  return lookUp(s).x;
}

// The mean extinction between scalars sf and sb (linear along the segment).
float meanExtinction(float sf, float sb)
{
  float width = (tableRange.y - tableRange.x) / (tableRange.z - 1.0);
  if (abs(sb - sf) < width) return 0.5 * (lookUp(sf).y + lookUp(sb).y);
  return (antiderivative(sb) - antiderivative(sf)) / (sb - sf);
}

// Colour and extinction at scalar s, given i, the first node above s (nodeCount if none; a node
// equal to s may stand either side): linear between nodes, constant beyond the ends.
vec4 valueAt(int i, float s)
{
  if (i <= 0) return nodeColorTau[0];
  if (i >= nodeCount) return nodeColorTau[nodeCount - 1];
  float t = (s - nodeValue[i - 1]) / (nodeValue[i] - nodeValue[i - 1]);
  return mix(nodeColorTau[i - 1], nodeColorTau[i], t);
}

// Psi for end optical depths a, c: the table at p = 1/sqrt(1+a), q = 1/sqrt(1+c), interpolated
// by hand (texture filtering may round its weights).
float psi(float a, float c)
{
  vec2 at = inversesqrt(1.0 + vec2(a, c)) * (psiTexels - 1.0);
  vec2 base = min(floor(at), vec2(psiTexels - 2.0));
  vec2 f = at - base;
  ivec2 i = ivec2(base);
  float p00 = texelFetch(psiTable, i, 0).r;
  float p10 = texelFetch(psiTable, i + ivec2(1, 0), 0).r;
  float p01 = texelFetch(psiTable, i + ivec2(0, 1), 0).r;
  float p11 = texelFetch(psiTable, i + ivec2(1, 1), 0).r;
  return mix(mix(p00, p10, f.x), mix(p01, p11, f.x), f.y);
}

// 1 - exp(-depth), by its series where the subtraction would lose digits: below 0.02 the
// series' truncation (depth^3 / 24, relative) stays under 3.4e-7, where 1 - exp(-depth) in float
// loses 6e-8 / depth.
float opacityOf(float depth)
{
  return depth < 0.02 ? depth * (1.0 - depth * (0.5 - depth / 6.0)) : 1.0 - exp(-depth);
}

// One piece of the segment, from front values f to back values b (colour, extinction) over
// `len`, behind transmittance T: premultiplied colour C_f Front + C_b Back (zooSegmentIntegral.h),
// for thin pieces its series to the second order (its coefficients written in from the
// integrator's own table when the program is built: FragmentSource).
void addPiece(vec4 f, vec4 b, float len, inout vec3 color, inout float T, inout float depth)
{
  float a = max(f.a, 0.0) * len;
  float c = max(b.a, 0.0) * len;
  float m = 0.5 * (a + c);
  float front, back, zeta;
  if (a + c < 0.02)
  {
    front = ZOO_THIN_FRONT;
    float opacity = opacityOf(m);
    back = opacity - front;
    zeta = 1.0 - opacity;
  }
  else
  {
    float p = psi(a, c);
    zeta = exp(-m);
    front = 1.0 - p;
    back = max(p - zeta, 0.0);
  }
  color += T * (f.rgb * front + b.rgb * back);
  T *= zeta;
  depth += m;
}

// Whether the pixel centre lies inside edge e (zoo::CoversPixel).
bool inside(vec3 e, vec2 at)
{
  float value = e.x * at.x + e.y * at.y + e.z;
  return value > 0.0 || (value == 0.0 && (e.x > 0.0 || (e.x == 0.0 && e.y > 0.0)));
}

void main()
{
  if (!inside(edge0, gl_FragCoord.xy) || !inside(edge1, gl_FragCoord.xy) ||
    !inside(edge2, gl_FragCoord.xy))
  {
    discard;
  }
  vec2 ndc = 2.0 * gl_FragCoord.xy / viewportSize - 1.0;
  vec3 origin = nearAt0 + ndc.x * nearPerX + ndc.y * nearPerY;
  vec3 dir = farAt0 + ndc.x * farPerX + ndc.y * farPerY - origin;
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
      vec4 p = ndcToWorld * vec4(ndc, 2.0 * z - 1.0, 1.0);
      float to = dot(p.xyz / p.w - origin, dir) / dot(dir, dir);
      if (to <= tf) discard;
      if (to < tb)
      {
        sb = sf + (sb - sf) * (to - tf) / (tb - tf);
        tb = to;
      }
    }
  }
  float len = max(tb - tf, 0.0) * length(dir);
  if (fragmentColors == 1)
  {
    // The segment split at every node strictly between sf and sb, the pieces composited front
    // to back (as zoo::IntegrateLinearSegment does).
    // One walk over the nodes: i is kept as the node just beyond the current scalar.
    vec3 color = vec3(0.0);
    float T = 1.0;
    float total = 0.0;
    float span = sb - sf;
    float at = sf;
    vec4 f;
    vec4 b;
    if (span >= 0.0)
    {
      int i = 0;
      while (i < nodeCount && nodeValue[i] <= sf) ++i;
      f = valueAt(i, sf);
      for (; len > 0.0 && i < nodeCount && nodeValue[i] < sb; ++i)
      {
        addPiece(f, nodeColorTau[i], (nodeValue[i] - at) / span * len, color, T, total);
        f = nodeColorTau[i];
        at = nodeValue[i];
      }
      b = span > 0.0 ? valueAt(i, sb) : f;
    }
    else
    {
      int i = nodeCount - 1;
      while (i >= 0 && nodeValue[i] >= sf) --i;
      f = valueAt(i + 1, sf);
      for (; len > 0.0 && i >= 0 && nodeValue[i] > sb; --i)
      {
        addPiece(f, nodeColorTau[i], (nodeValue[i] - at) / span * len, color, T, total);
        f = nodeColorTau[i];
        at = nodeValue[i];
      }
      b = valueAt(i + 1, sb);
    }
    if (len > 0.0)
    {
      addPiece(f, b, span != 0.0 ? (sb - at) / span * len : len, color, T, total);
    }
    gl_FragData[0] = vec4(color, opacityOf(total));
    return;
  }
  float alpha = opacityOf(len * max(meanExtinction(sf, sb), 0.0));
  gl_FragData[0] = vec4(meanColor * alpha, alpha);
}
)";

// The fragment shader with the thin pieces' Front (the terms of total degree <= 2 of
// zooSegmentIntegral.h's series, truncation below 2e-7 for a + c < 0.02) written in from the
// integrator's table, so that the shader holds no copy of its coefficients.
const std::string& FragmentSource()
{
  static const std::string source = [] {
    auto coefficient = [](int k, int m) { return zoo::segment_detail::FrontCoefficient(k, m); };
    std::ostringstream front;
    front << std::scientific << std::setprecision(9);
    front << "(" << coefficient(1, 0) << ") * a + (" << coefficient(0, 1) << ") * c + ("
          << coefficient(2, 0) << ") * a * a + (" << coefficient(1, 1) << ") * a * c + ("
          << coefficient(0, 2) << ") * c * c";
    std::string text = FragmentShader;
    const std::string token = "ZOO_THIN_FRONT";
    for (auto at = text.find(token); at != std::string::npos; at = text.find(token, at))
    {
      text.replace(at, token.size(), front.str());
    }
    return text;
  }();
  return source;
}

// Texels of the extinction table.
constexpr int TableSize = 2048;

// Readies `texture` for `window`'s context, sampled with `filter` and clamped at its edges: a
// texture name made in another context is freed there first (it means nothing in this one).
void PrepareTexture(vtkTextureObject* texture, vtkOpenGLRenderWindow* window, int filter)
{
  vtkOpenGLRenderWindow* old = texture->GetContext();
  if (old && old != window)
  {
    texture->ReleaseGraphicsResources(old);
  }
  texture->SetContext(window);
  texture->SetMinificationFilter(filter);
  texture->SetMagnificationFilter(filter);
  texture->SetWrapS(vtkTextureObject::ClampToEdge);
  texture->SetWrapT(vtkTextureObject::ClampToEdge);
}
}

FanCompositor::FanCompositor() = default;

bool FanCompositor::CanIntegrateInFragments(const LinearTransferFunction& tf)
{
  return !tf.Values.empty() && tf.Values.size() <= static_cast<std::size_t>(MaxFragmentNodes);
}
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

  this->Program =
    window->GetShaderCache()->ReadyShaderProgram(VertexShader, FragmentSource().c_str(), "");
  if (!this->Program)
  {
    state->PopFramebufferBindings();
    error = "the fan shaders do not compile in this OpenGL context";
    return false;
  }
  this->HaveDepth = opaqueDepth != nullptr;
  if (this->HaveDepth)
  {
    PrepareTexture(this->Depth, window, vtkTextureObject::Nearest);
    this->Depth->Create2DFromRaw(width, height, 1, VTK_FLOAT, const_cast<float*>(opaqueDepth));
    this->Depth->Activate();
    this->Program->SetUniformi("opaqueDepth", this->Depth->GetTextureUnit());
  }
  this->Program->SetUniformi("useOpaqueDepth", this->HaveDepth ? 1 : 0);
  // The extinction table, rebuilt only when the transfer function or the context changed.
  if (this->TableVersion != frame.TransferFunctionVersion ||
    this->ExtinctionTable->GetContext() != window || this->ExtinctionTable->GetHandle() == 0)
  {
    this->BuildExtinctionTable(window, *frame.TransferFunction);
    this->TableVersion = frame.TransferFunctionVersion;
  }
  this->ExtinctionTable->Activate();
  this->Program->SetUniformi("extinctionTable", this->ExtinctionTable->GetTextureUnit());
  this->Program->SetUniform4f("tableRange", this->TableRange);
  this->Program->SetUniform2f("tableEnds", this->TableEnds);
  this->FragmentColors = frame.FragmentColors && CanIntegrateInFragments(*frame.TransferFunction);
  this->Program->SetUniformi("fragmentColors", this->FragmentColors ? 1 : 0);
  if (this->FragmentColors)
  {
    // The Psi table: the same for every transfer function, made once per context.
    if (this->PsiTable->GetContext() != window || this->PsiTable->GetHandle() == 0)
    {
      static const std::vector<float> psi = BuildPsiTable(PsiTableSize);
      PrepareTexture(this->PsiTable, window, vtkTextureObject::Nearest);
      this->PsiTable->Create2DFromRaw(
        PsiTableSize, PsiTableSize, 1, VTK_FLOAT, const_cast<float*>(psi.data()));
    }
    this->PsiTable->Activate();
    this->Program->SetUniformi("psiTable", this->PsiTable->GetTextureUnit());
    this->Program->SetUniformf("psiTexels", static_cast<float>(PsiTableSize));
    const LinearTransferFunction& tf = *frame.TransferFunction;
    const int nodes = static_cast<int>(tf.Values.size());
    std::vector<float> values(MaxFragmentNodes, 0.0f), colorTau(4 * MaxFragmentNodes, 0.0f);
    for (int i = 0; i < nodes; ++i)
    {
      values[i] = static_cast<float>(tf.Values[i]);
      colorTau[4 * i] = static_cast<float>(tf.Red[i]);
      colorTau[4 * i + 1] = static_cast<float>(tf.Green[i]);
      colorTau[4 * i + 2] = static_cast<float>(tf.Blue[i]);
      colorTau[4 * i + 3] = static_cast<float>(std::max(tf.Extinction[i], 0.0));
    }
    this->Program->SetUniformi("nodeCount", nodes);
    this->Program->SetUniform1fv("nodeValue", MaxFragmentNodes, values.data());
    this->Program->SetUniform4fv(
      "nodeColorTau", MaxFragmentNodes, reinterpret_cast<const float(*)[4]>(colorTau.data()));
  }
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
  auto unproject = [&frame](double x, double y, double z, double out[3]) {
    const double* m = frame.NdcToWorld;
    double h[4];
    for (int r = 0; r < 4; ++r)
    {
      h[r] = m[4 * r] * x + m[4 * r + 1] * y + m[4 * r + 2] * z + m[4 * r + 3];
    }
    for (int k = 0; k < 3; ++k)
    {
      out[k] = h[k] / h[3];
    }
  };
  for (int plane = 0; plane < 2; ++plane)
  {
    const double z = plane == 0 ? -1.0 : 1.0;
    double at0[3], atX[3], atY[3];
    unproject(0.0, 0.0, z, at0);
    unproject(1.0, 0.0, z, atX);
    unproject(0.0, 1.0, z, atY);
    float a[3], px[3], py[3];
    for (int k = 0; k < 3; ++k)
    {
      a[k] = static_cast<float>(at0[k]);
      px[k] = static_cast<float>(atX[k] - at0[k]);
      py[k] = static_cast<float>(atY[k] - at0[k]);
    }
    this->Program->SetUniform3f(plane == 0 ? "nearAt0" : "farAt0", a);
    this->Program->SetUniform3f(plane == 0 ? "nearPerX" : "farPerX", px);
    this->Program->SetUniform3f(plane == 0 ? "nearPerY" : "farPerY", py);
  }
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
  const char* const edgeNames[3] = { "edge0In", "edge1In", "edge2In" };
  for (int k = 0; k < 3; ++k)
  {
    this->Array->AddAttributeArray(this->Program, this->Buffer, edgeNames[k],
      static_cast<int>(offsetof(FanVertex, Edges) + 3 * k * sizeof(float)), stride, VTK_FLOAT, 3,
      false);
  }
  return true;
}

void FanCompositor::BuildExtinctionTable(
  vtkOpenGLRenderWindow* window, const LinearTransferFunction& tf)
{
  // Antiderivative and extinction sampled over the nodes' range; the antiderivative exact at the
  // texels (the trapezoid rule split at every node between two texels).
  const double lo = tf.Values.front();
  const double hi = tf.Values.size() > 1 && tf.Values.back() > lo ? tf.Values.back() : lo + 1.0;
  std::vector<float> table(2 * TableSize);
  double integral = 0.0, previous = 0.0, rgb[3];
  std::size_t next = 0; // the first node beyond the previous texel
  for (int k = 0; k < TableSize; ++k)
  {
    const double value = lo + (hi - lo) * k / (TableSize - 1);
    double extinction;
    tf.Evaluate(value, rgb, extinction);
    if (k > 0)
    {
      double a = lo + (hi - lo) * (k - 1) / (TableSize - 1), ea = previous;
      for (; next < tf.Values.size() && tf.Values[next] < value; ++next)
      {
        if (tf.Values[next] > a)
        {
          double en;
          tf.Evaluate(tf.Values[next], rgb, en);
          integral += 0.5 * (ea + en) * (tf.Values[next] - a);
          a = tf.Values[next];
          ea = en;
        }
      }
      integral += 0.5 * (ea + extinction) * (value - a);
    }
    previous = extinction;
    table[2 * k] = static_cast<float>(integral);
    table[2 * k + 1] = static_cast<float>(extinction);
  }
  double first, last;
  tf.Evaluate(lo, rgb, first);
  tf.Evaluate(hi, rgb, last);
  this->TableRange[0] = static_cast<float>(lo);
  this->TableRange[1] = static_cast<float>(hi);
  this->TableRange[2] = static_cast<float>(TableSize);
  this->TableRange[3] = static_cast<float>(integral);
  this->TableEnds[0] = static_cast<float>(first);
  this->TableEnds[1] = static_cast<float>(last);
  PrepareTexture(this->ExtinctionTable, window, vtkTextureObject::Linear);
  this->ExtinctionTable->Create2DFromRaw(TableSize, 1, 2, VTK_FLOAT, table.data());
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
  // A software OpenGL (llvmpipe) keeps every block's triangles until it rasterizes the frame:
  // waiting for it every few blocks bounds that memory, flushing in between keeps it busy.
  if (++this->Draws % 4 == 0)
  {
    glFinish();
  }
  else
  {
    glFlush();
  }
}

void FanCompositor::End(ImageBuffer<double>& rgba)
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
  this->ExtinctionTable->Deactivate();
  if (this->FragmentColors)
  {
    this->PsiTable->Deactivate();
  }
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
  this->ExtinctionTable->ReleaseGraphicsResources(window);
  this->PsiTable->ReleaseGraphicsResources(window);
  this->Program = nullptr;
  this->Populated = false;
}
}
