// Draws vtkIsoRayCastMapper's traced image into the framebuffer: a full-viewport quad that
// blends the premultiplied colour over what is drawn and writes each hit's window depth, so the
// surface and opaque geometry hide each other both ways. Not wrapped.
#pragma once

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

  /// Draws `rgba` (premultiplied, alpha 0 where nothing was hit) and `depth` (window depths),
  /// width x height, over the current viewport. False when the shader does not compile.
  bool draw(vtkOpenGLRenderWindow* window, int width, int height, const unsigned char* rgba, const float* depth);
  void releaseGraphicsResources(vtkWindow* window);

private:
  std::unique_ptr<vtkOpenGLQuadHelper> quad_;
  vtkNew<vtkTextureObject> color_;
  vtkNew<vtkTextureObject> depth_;
};
} // namespace isokd::vtk
