#include "vtkIsoImageCompositor.h"

#include "vtkOpenGLRenderUtilities.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkShaderProgram.h"
#include "vtk_glew.h"

namespace isokd::vtk
{
namespace
{
// The quads over the blocks that hold a hit: corners in normalized device coordinates, and in
// the textures of the traced region.
const char* HitQuadsShader = R"(
//VTK::System::Dec
in vec4 vertexMC;
in vec2 tcoordMC;
out vec2 texCoord;
void main()
{
  gl_Position = vertexMC;
  texCoord = tcoordMC;
}
)";
// Colour where a surface was hit (premultiplied by its accumulated opacity, blended over what
// is drawn), the exact depth of the first hit written to the z-buffer.
const char* CompositeShader = R"(
//VTK::System::Dec
in vec2 texCoord;
uniform sampler2D colorTexture;
uniform sampler2D depthTexture;
//VTK::Output::Dec
void main()
{
  vec4 color = texture(colorTexture, texCoord);
  if (color.a == 0.0)
  {
    discard;
  }
  gl_FragData[0] = color;
  gl_FragDepth = texture(depthTexture, texCoord).r;
}
)";

/// Side of the blocks of pixels that are drawn or left out whole.
constexpr int QuadBlock = 8;

/// Whether a pixel of the rows [y0, y1) and columns [x0, x1) of `image` shows a surface (alpha).
bool anyHit(const RenderedImage& image, int x0, int x1, int y0, int y1)
{
  std::uint8_t alpha = 0;
  for (int y = y0; y < y1; ++y)
  {
    const std::uint8_t* row = &image.rgba[4 * (std::size_t(y) * image.width + x0)];
    for (int x = 0; x < x1 - x0; ++x)
    {
      alpha |= row[4 * x + 3];
    }
  }
  return alpha != 0;
}
} // namespace

void ImageCompositor::findHitQuads(const RenderedImage& image)
{
  // Per row of blocks, each run of blocks that hold a hit becomes a quad (two triangles).
  const PixelRect& r = image.traced;
  vertices_.clear();
  tcoords_.clear();
  indices_.clear();
  auto corner = [&](int x, int y)
  {
    vertices_.insert(vertices_.end(),
      { 2.0f * float(x) / float(image.width) - 1.0f, 2.0f * float(y) / float(image.height) - 1.0f, 0.0f });
    tcoords_.insert(tcoords_.end(), { float(x - r.x0) / float(r.x1 - r.x0), float(y - r.y0) / float(r.y1 - r.y0) });
  };
  for (int y0 = r.y0; y0 < r.y1; y0 += QuadBlock)
  {
    const int y1 = std::min(y0 + QuadBlock, r.y1);
    for (int x = r.x0; x < r.x1;)
    {
      const int x0 = x;
      while (x < r.x1 && anyHit(image, x, std::min(x + QuadBlock, r.x1), y0, y1))
      {
        x = std::min(x + QuadBlock, r.x1);
      }
      if (x == x0)
      {
        x = std::min(x + QuadBlock, r.x1); // a block without hits
        continue;
      }
      const GLuint first = GLuint(vertices_.size() / 3);
      corner(x0, y0);
      corner(x, y0);
      corner(x, y1);
      corner(x0, y1);
      indices_.insert(indices_.end(), { first, first + 1, first + 2, first, first + 2, first + 3 });
      x = std::min(x + QuadBlock, r.x1); // the block that ended the run holds no hit
    }
  }
}

namespace
{
/// Whether `texture` already holds a 2-D texture of width x height for `window`: then a frame's
/// pixels replace its contents (glTexSubImage2D) instead of a new texture being made.
bool fits(vtkTextureObject* texture, vtkOpenGLRenderWindow* window, int width, int height)
{
  return texture->GetHandle() != 0 && texture->GetContext() == window && texture->GetTarget() == GL_TEXTURE_2D &&
    int(texture->GetWidth()) == width && int(texture->GetHeight()) == height;
}
} // namespace

ImageCompositor::ImageCompositor() = default;
ImageCompositor::~ImageCompositor() = default;

void ImageCompositor::releaseGraphicsResources(vtkWindow* window)
{
  program_ = nullptr; // the window's shader cache releases it
  vao_->ReleaseGraphicsResources();
  color_->ReleaseGraphicsResources(window);
  depth_->ReleaseGraphicsResources(window);
}

bool ImageCompositor::draw(vtkOpenGLRenderWindow* window, const RenderedImage& image, bool opaque)
{
  const PixelRect& region = image.traced;
  const int width = region.x1 - region.x0, height = region.y1 - region.y0;
  if (width <= 0 || height <= 0)
  {
    return true; // nothing traced, nothing to draw
  }
  color_->SetContext(window);
  depth_->SetContext(window);
  // The region's rows out of the whole image, tightly packed whatever pixel-store state the
  // application (e.g. Qt) left behind; the defaults again afterwards.
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, image.width);
  glPixelStorei(GL_UNPACK_SKIP_ROWS, region.y0);
  glPixelStorei(GL_UNPACK_SKIP_PIXELS, region.x0);
  if (fits(color_, window, width, height) && fits(depth_, window, width, height))
  {
    // (Bound and released as Create2DFromRaw does.)
    color_->Bind();
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
    color_->Deactivate();
    depth_->Bind();
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width, height, GL_RED, GL_FLOAT, image.windowDepth.data());
    depth_->Deactivate();
  }
  else
  {
    color_->Create2DFromRaw(width, height, 4, VTK_UNSIGNED_CHAR, const_cast<std::uint8_t*>(image.rgba.data()));
    // The depths as a one-channel float colour texture: sampled as fast as the colour (a depth
    // texture takes llvmpipe's slower path), all 32 bits kept.
    depth_->SetInternalFormat(GL_R32F);
    depth_->Create2DFromRaw(width, height, 1, VTK_FLOAT, const_cast<float*>(image.windowDepth.data()));
  }
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glPixelStorei(GL_UNPACK_SKIP_ROWS, 0);
  glPixelStorei(GL_UNPACK_SKIP_PIXELS, 0);
  for (vtkTextureObject* texture : { color_.Get(), depth_.Get() })
  {
    texture->SetMinificationFilter(vtkTextureObject::Nearest);
    texture->SetMagnificationFilter(vtkTextureObject::Nearest);
    texture->SetWrapS(vtkTextureObject::ClampToEdge);
    texture->SetWrapT(vtkTextureObject::ClampToEdge);
  }
  vtkOpenGLShaderCache* shaders = window->GetShaderCache();
  if (!program_ || !shaders->ReadyShaderProgram(program_))
  {
    program_ = shaders->ReadyShaderProgram(HitQuadsShader, CompositeShader, "");
  }
  if (!program_ || !program_->GetCompiled())
  {
    return false;
  }
  findHitQuads(image);
  if (indices_.empty())
  {
    return true; // no hit: nothing to draw
  }
  vtkOpenGLState* state = window->GetState();
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglDepthFunc depthFunc(state);
  vtkOpenGLState::ScopedglDepthMask depthMask(state);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(state);
  state->vtkglEnable(GL_DEPTH_TEST);
  if (opaque)
  {
    state->vtkglDisable(GL_BLEND); // "over" with alpha 1 is the colour itself
  }
  else
  {
    state->vtkglEnable(GL_BLEND); // premultiplied "over": opaque pixels replace, translucent ones blend
    state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  }
  state->vtkglDepthFunc(GL_LEQUAL);
  state->vtkglDepthMask(GL_TRUE);
  color_->Activate();
  depth_->Activate();
  program_->SetUniformi("colorTexture", color_->GetTextureUnit());
  program_->SetUniformi("depthTexture", depth_->GetTextureUnit());
  vtkOpenGLRenderUtilities::RenderTriangles(vertices_.data(), unsigned(vertices_.size() / 3), indices_.data(),
    unsigned(indices_.size()), tcoords_.data(), program_, vao_);
  depth_->Deactivate();
  color_->Deactivate();
  return true;
}

} // namespace isokd::vtk
