// Scenes that reach every part of the frame kernel: several surfaces, translucency, shadows
// and ambient occlusion, a placed volume under a projection with a clip plane, another
// intersection method (TestKernels, FrameDigest).
#pragma once

#include "isokd/AnalyticFields.h"
#include "isokd/RayCaster.h"

#include <glm/gtc/matrix_transform.hpp>

#include <functional>
#include <string>
#include <vector>

namespace isokd::testing
{
/// A scene: a volume, its kD-tree, a camera and what the settings change.
struct KernelScene
{
  std::string name;
  FloatVolume volume;
  std::function<void(RenderSettings&, Camera&)> set;

  /// The scene's frame (83x61: partial packets and groups too, 2 threads) by `kernel`, as
  /// packets or ray by ray.
  RenderResult draw(InstructionSet kernel, bool packets) const
  {
    const KdTree tree(volume.view, KdTreeOptions{});
    Camera camera;
    camera.resetToBounds(volume.view.boundsMin(), volume.view.boundsMax());
    camera.elevation(25);
    camera.azimuth(35);
    camera.orthogonalizeViewUp();
    RenderSettings settings;
    settings.width = 83;
    settings.height = 61;
    settings.threads = 2;
    settings.surfaces = { { 0.0, glm::dvec3(0.9, 0.8, 0.7), 1.0 } };
    set(settings, camera);
    settings.instructionSet = kernel;
    settings.coherentPackets = packets;
    return render(volume.view, { Acceleration::KdTree, nullptr, &tree }, camera, settings);
  }
};

inline std::vector<KernelScene> kernelScenes()
{
  std::vector<KernelScene> all;
  all.push_back(
    { "sphere", sphereDistanceVolume(40, glm::dvec3(0.1, -0.05, 0.0), 0.6), [](RenderSettings&, Camera&) {} });
  all.push_back(
    { "torus, translucent outer surface", torusDistanceVolume(48, 0.6, 0.25), [](RenderSettings& s, Camera&) {
       s.surfaces = { { 0.1, glm::dvec3(0.2, 0.6, 1.0), 0.4 }, { -0.05, glm::dvec3(1.0), 1.0 } };
     } });
  all.push_back({ "torus, shadows and ambient occlusion", torusDistanceVolume(32, 0.6, 0.25),
    [](RenderSettings& s, Camera&)
    {
      s.shading.shadows = true;
      s.shading.ambientOcclusionSamples = 4;
      Light light;
      light.direction = glm::dvec3(0.3, 0.2, 1.0);
      s.shading.lights = { light };
    } });
  all.push_back({ "placed, projected, clipped", sphereDistanceVolume(32, glm::dvec3(0.0), 0.6),
    [](RenderSettings& s, Camera& camera)
    {
      const glm::dmat4 toWorld = glm::rotate(
        glm::translate(glm::dmat4(1.0), glm::dvec3(0.3, -0.2, 0.1)), 0.7, glm::normalize(glm::dvec3(1.0, 2.0, 0.5)));
      s.scene.worldToVolume = glm::inverse(toWorld);
      s.scene.clipToWorld = glm::inverse(glm::perspective(glm::radians(30.0), 1.0, 0.5, 20.0) *
        glm::lookAt(camera.position, camera.focalPoint, camera.viewUp));
      s.scene.clipPlanes = { glm::dvec4(0.3, 0.2, -1.0, 0.05) };
    } });
  all.push_back({ "Marschner-Lobb, one translucent surface (layers in the lanes)", marschnerLobbVolume(41),
    [](RenderSettings& s, Camera&) {
      s.surfaces = { { 0.5, glm::dvec3(0.8, 0.9, 1.0), 0.3 } };
    } });
  all.push_back({ "Marschner-Lobb, Neubauer", marschnerLobbVolume(41),
    [](RenderSettings& s, Camera&)
    {
      s.surfaces = { { 0.5, glm::dvec3(1.0), 1.0 } };
      s.method = IntersectionMethod::Neubauer;
    } });
  return all;
}
} // namespace isokd::testing
