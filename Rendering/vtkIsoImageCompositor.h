// Draws vtkIsoRayCastMapper's traced image into the framebuffer: quads over the blocks of the
// traced region that hold a hit (the rest of the image is background) blend the premultiplied
// colour over what is drawn and write each hit's window depth, so the surface and opaque
// geometry hide each other both ways. Only the region is uploaded. Not wrapped.
#pragma once

#include "isokd/RayCaster.h"
#include "vtkNew.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkTextureObject.h"

#include <vector>

class vtkOpenGLRenderWindow;
class vtkShaderProgram;
class vtkWindow;

namespace isokd::vtk
{
class ImageCompositor
{
public:
  ImageCompositor();
  ~ImageCompositor();

  /// Draws the traced region of `image` (its colour premultiplied, alpha 0 where nothing was hit,
  /// and its window depths), the image spanning the current viewport. `opaque`: every hit has
  /// alpha 1 (no translucent surface), so its colour replaces what is drawn, without blending
  /// (the same pixels, and the rasteriser's blend stage left out). False when the shader does
  /// not compile.
  bool draw(vtkOpenGLRenderWindow* window, const RenderedImage& image, bool opaque);
  void releaseGraphicsResources(vtkWindow* window);

private:
  /// The quads (vertices_, tcoords_, indices_) over the image's 8x8-pixel blocks of the traced
  /// region that hold a hit: the others would only be discarded, pixel by pixel.
  void findHitQuads(const RenderedImage& image);

  vtkShaderProgram* program_ = nullptr; ///< owned by the window's shader cache
  vtkNew<vtkOpenGLVertexArrayObject> vao_;
  vtkNew<vtkTextureObject> color_;
  vtkNew<vtkTextureObject> depth_;
  std::vector<float> vertices_, tcoords_;
  std::vector<unsigned int> indices_;
};
} // namespace isokd::vtk
