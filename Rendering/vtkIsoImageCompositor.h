// Draws vtkIsoRayCastMapper's traced image into the framebuffer: a quad over the traced region
// of the viewport (the rest of the image is background) that blends the premultiplied colour
// over what is drawn and writes each hit's window depth, so the surface and opaque geometry hide
// each other both ways. Only the region is uploaded. Not wrapped.
#pragma once

#include "isokd/RayCaster.h"
#include "vtkNew.h"
#include "vtkTextureObject.h"

#include <memory>

class vtkOpenGLQuadHelper;
class vtkOpenGLRenderWindow;
class vtkWindow;

namespace isokd::vtk
{
class ImageCompositor
{
public:
  ImageCompositor();
  ~ImageCompositor();

  /// Draws the traced region of `image` (its colour premultiplied, alpha 0 where nothing was hit,
  /// and its window depths), the image spanning the current viewport. False when the shader
  /// does not compile.
  bool draw(vtkOpenGLRenderWindow* window, const RenderedImage& image);
  void releaseGraphicsResources(vtkWindow* window);

private:
  std::unique_ptr<vtkOpenGLQuadHelper> quad_;
  vtkNew<vtkTextureObject> color_;
  vtkNew<vtkTextureObject> depth_;
};
} // namespace isokd::vtk
