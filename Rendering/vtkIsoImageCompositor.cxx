#include "vtkIsoImageCompositor.h"

#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkShaderProgram.h"
#include "vtk_glew.h"

namespace isokd::vtk
{
namespace
{
// The quad over the traced region: its corners in normalized device coordinates.
const char* RegionQuadShader = R"(
//VTK::System::Dec
in vec4 ndCoordIn;
in vec2 texCoordIn;
uniform vec2 regionLow;
uniform vec2 regionHigh;
out vec2 texCoord;
void main()
{
  gl_Position = vec4(mix(regionLow, regionHigh, texCoordIn), ndCoordIn.z, ndCoordIn.w);
  texCoord = texCoordIn;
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
  if (quad_)
  {
    quad_->ReleaseGraphicsResources(window);
    quad_.reset();
  }
  color_->ReleaseGraphicsResources(window);
  depth_->ReleaseGraphicsResources(window);
}

bool ImageCompositor::draw(vtkOpenGLRenderWindow* window, const RenderedImage& image)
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
    // texture takes llvmpipe's slower path: 1.5 ms more a 1024x1024 frame), all 32 bits kept.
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
  if (!quad_)
  {
    quad_ = std::make_unique<vtkOpenGLQuadHelper>(window, RegionQuadShader, CompositeShader, "");
  }
  else
  {
    window->GetShaderCache()->ReadyShaderProgram(quad_->Program);
  }
  if (!quad_->Program || !quad_->Program->GetCompiled())
  {
    return false;
  }
  vtkOpenGLState* state = window->GetState();
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglDepthFunc depthFunc(state);
  vtkOpenGLState::ScopedglDepthMask depthMask(state);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(state);
  state->vtkglEnable(GL_DEPTH_TEST);
  state->vtkglEnable(GL_BLEND); // premultiplied "over": opaque pixels replace, translucent ones blend
  state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  state->vtkglDepthFunc(GL_LEQUAL);
  state->vtkglDepthMask(GL_TRUE);
  color_->Activate();
  depth_->Activate();
  quad_->Program->SetUniformi("colorTexture", color_->GetTextureUnit());
  quad_->Program->SetUniformi("depthTexture", depth_->GetTextureUnit());
  const float low[2] = { 2.0f * region.x0 / image.width - 1.0f, 2.0f * region.y0 / image.height - 1.0f };
  const float high[2] = { 2.0f * region.x1 / image.width - 1.0f, 2.0f * region.y1 / image.height - 1.0f };
  quad_->Program->SetUniform2f("regionLow", low);
  quad_->Program->SetUniform2f("regionHigh", high);
  quad_->Render();
  depth_->Deactivate();
  color_->Deactivate();
  return true;
}

} // namespace isokd::vtk
