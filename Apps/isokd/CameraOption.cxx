// --camera parsing: angles or an anchors camera file (JSON: position, focal, up, angle, W).
#include "CameraOption.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace isokd::cli
{

void CameraOption::add(CLI::App& app)
{
  app
    .add_option("--camera", spec,
      "elevation,azimuth[,zoom] in degrees applied after VTK's ResetCamera view (default 30,30, as "
      "the anchors), or a *_camera.json written by ../shared/bench/anchors_vtk.py")
    ->capture_default_str();
  app.add_flag("--parallel", parallel, "orthographic projection instead of a pinhole camera");
}

Camera framedCamera(const glm::dvec3& lo, const glm::dvec3& hi, double aspect, double elevation, double azimuth,
  double zoom, bool parallel)
{
  Camera camera; // vtkCamera's defaults: at (0,0,1) looking at the origin, view up +y, 30 degrees
  camera.parallelProjection = parallel;
  camera.resetToBounds(lo, hi, aspect);
  camera.elevation(elevation);
  camera.azimuth(azimuth);
  camera.orthogonalizeViewUp();
  camera.zoom(zoom);
  return camera;
}

namespace
{
glm::dvec3 vector3(const nlohmann::json& j, const char* key, const std::string& path)
{
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != 3)
  {
    throw InvalidInput("camera file " + path + " needs \"" + key + "\" as an array of 3 numbers");
  }
  return { j[key][0].get<double>(), j[key][1].get<double>(), j[key][2].get<double>() };
}

Camera fromJson(const std::string& path, int& width)
{
  std::ifstream in(path);
  nlohmann::json j;
  try
  {
    in >> j;
    Camera camera;
    camera.position = vector3(j, "position", path);
    camera.focalPoint = vector3(j, "focal", path);
    camera.viewUp = vector3(j, "up", path);
    camera.viewAngle = j.value("angle", 30.0);
    camera.parallelProjection = j.value("parallel", false);
    camera.parallelScale = j.value("parallel_scale", 1.0);
    if (j.contains("W"))
    {
      // The image width the camera was made for; a width the tool cannot draw is an error, not ignored.
      const nlohmann::json& w = j["W"];
      if (!w.is_number_integer() || w.get<std::int64_t>() < 1 || w.get<std::int64_t>() > 32768)
      {
        throw InvalidInput(
          "camera file " + path + ": \"W\" must be an image width of 1..32768 pixels, got " + w.dump());
      }
      width = w.get<int>();
    }
    camera.validate();
    return camera;
  }
  catch (const nlohmann::json::exception& e)
  {
    throw InvalidInput("camera file " + path + " is not valid JSON: " + e.what());
  }
}
} // namespace

Camera CameraOption::resolve(const glm::dvec3& lo, const glm::dvec3& hi, double aspect, int& jsonWidth) const
{
  jsonWidth = 0;
  if (std::filesystem::path(spec).extension() == ".json")
  {
    if (!std::filesystem::is_regular_file(spec))
    {
      throw InvalidInput("camera file " + spec + " does not exist");
    }
    Camera camera = fromJson(spec, jsonWidth);
    camera.parallelProjection = camera.parallelProjection || parallel;
    return camera;
  }
  std::vector<double> values;
  std::stringstream in(spec);
  std::string item;
  while (std::getline(in, item, ','))
  {
    try
    {
      std::size_t used = 0;
      values.push_back(std::stod(item, &used));
      if (used != item.size())
      {
        throw std::invalid_argument(item);
      }
    }
    catch (const std::exception&)
    {
      throw InvalidInput("--camera expects elevation,azimuth[,zoom] or a .json file, got '" + spec + "'");
    }
  }
  if (values.size() < 2 || values.size() > 3)
  {
    throw InvalidInput("--camera expects elevation,azimuth[,zoom] or a .json file, got '" + spec + "'");
  }
  return framedCamera(lo, hi, aspect, values[0], values[1], values.size() == 3 ? values[2] : 1.0, parallel);
}

} // namespace isokd::cli
