// The strongest CPU anchor: Embree 3 from C++ tracing the flying-edges mesh of an iso-surface
// with 16-wide ray packets (rtcIntersect16, coherent context) over 4x4 pixel tiles on OpenMP
// threads, the same pinhole camera as ../shared/bench/anchors_embree.py (primary rays, no
// shading). Input: what anchors_vtk.py wrote: the mesh as NumPy files <prefix>_verts.npy
// (float32, x y z per vertex) and <prefix>_tris.npy (int32, 3 indices per triangle), and
// <prefix>_camera.json. Output: one JSON line with the BVH build time and the frame times.
//
//   isokd-embree-anchor <prefix> <threads> <frames>
#include <embree3/rtcore.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

namespace
{
/// The data of a little-endian, C-order NumPy file (format 1.0) of dtype `descr` ('<f4', '<i4').
template<class T>
std::vector<T> readNpy(const std::string& path, const std::string& descr)
{
  std::ifstream file(path, std::ios::binary);
  if (!file)
  {
    throw std::runtime_error("cannot read " + path);
  }
  const std::vector<char> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (bytes.size() < 10 || std::memcmp(bytes.data(), "\x93NUMPY\x01", 7) != 0)
  {
    throw std::runtime_error(path + " is not a NumPy 1.x file");
  }
  const std::size_t headerLength = std::uint8_t(bytes[8]) | (std::size_t(std::uint8_t(bytes[9])) << 8);
  const std::string header(bytes.data() + 10, std::min(bytes.size() - 10, headerLength));
  if (header.find("'" + descr + "'") == std::string::npos || header.find("'fortran_order': False") == std::string::npos)
  {
    throw std::runtime_error(path + ": expected C-order " + descr + " data, got " + header);
  }
  const std::size_t offset = 10 + headerLength;
  std::vector<T> values((bytes.size() - std::min(bytes.size(), offset)) / sizeof(T));
  std::memcpy(values.data(), bytes.data() + offset, values.size() * sizeof(T));
  return values;
}

struct Vec
{
  double x, y, z;
  Vec operator+(const Vec& o) const { return { x + o.x, y + o.y, z + o.z }; }
  Vec operator-(const Vec& o) const { return { x - o.x, y - o.y, z - o.z }; }
  Vec operator*(double s) const { return { x * s, y * s, z * s }; }
};
Vec cross(const Vec& a, const Vec& b)
{
  return { a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x };
}
Vec normalize(const Vec& v)
{
  return v * (1.0 / std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z));
}
Vec vec(const nlohmann::json& j)
{
  return { j[0].get<double>(), j[1].get<double>(), j[2].get<double>() };
}
} // namespace

int main(int argc, char* argv[])
{
  if (argc < 4)
  {
    std::cerr << "usage: isokd-embree-anchor <prefix> <threads> <frames>\n";
    return 1;
  }
  const std::string prefix = argv[1];
  const int threads = std::stoi(argv[2]), frames = std::stoi(argv[3]);
  try
  {
    const std::vector<float> vertices = readNpy<float>(prefix + "_verts.npy", "<f4");
    const std::vector<unsigned> triangles = readNpy<unsigned>(prefix + "_tris.npy", "<i4");
    std::ifstream cameraFile(prefix + "_camera.json");
    const nlohmann::json camera = nlohmann::json::parse(cameraFile);
    const int W = camera["W"].get<int>();

    const std::string config = "threads=" + std::to_string(threads);
    RTCDevice device = rtcNewDevice(config.c_str());
    const auto buildStart = std::chrono::steady_clock::now();
    RTCScene scene = rtcNewScene(device);
    RTCGeometry mesh = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      mesh, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertices.size() / 3));
    std::copy(vertices.begin(), vertices.end(), v);
    auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      mesh, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles.size() / 3));
    std::copy(triangles.begin(), triangles.end(), t);
    rtcCommitGeometry(mesh);
    rtcAttachGeometry(scene, mesh);
    rtcReleaseGeometry(mesh);
    rtcCommitScene(scene);
    const double build = std::chrono::duration<double>(std::chrono::steady_clock::now() - buildStart).count();

    const Vec eye = vec(camera["position"]), focal = vec(camera["focal"]), up = vec(camera["up"]);
    const Vec d = normalize(focal - eye), r = normalize(cross(d, up)), u = cross(r, d);
    const double h = std::tan(camera["angle"].get<double>() * M_PI / 360.0);
    const int tiles = W / 4;
    std::vector<double> times;
    long hits = 0;
    for (int frame = 0; frame < frames; ++frame)
    {
      const auto start = std::chrono::steady_clock::now();
      long frameHits = 0;
#pragma omp parallel for schedule(dynamic, 16) num_threads(threads) reduction(+ : frameHits)
      for (int tile = 0; tile < tiles * tiles; ++tile)
      {
        const int x0 = (tile % tiles) * 4, y0 = (tile / tiles) * 4;
        alignas(64) int valid[16];
        alignas(64) RTCRayHit16 packet;
        for (int i = 0; i < 16; ++i)
        {
          const int x = x0 + i % 4, y = y0 + i / 4;
          const double px = ((x + 0.5) / W * 2 - 1) * h, py = ((y + 0.5) / W * 2 - 1) * h;
          const Vec dir = normalize(d + r * px + u * py);
          valid[i] = -1;
          packet.ray.org_x[i] = float(eye.x);
          packet.ray.org_y[i] = float(eye.y);
          packet.ray.org_z[i] = float(eye.z);
          packet.ray.dir_x[i] = float(dir.x);
          packet.ray.dir_y[i] = float(dir.y);
          packet.ray.dir_z[i] = float(dir.z);
          packet.ray.tnear[i] = 0.0f;
          packet.ray.tfar[i] = INFINITY;
          packet.ray.mask[i] = 0xFFFFFFFFu;
          packet.ray.time[i] = 0.0f;
          packet.ray.flags[i] = 0;
          packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
          packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
        }
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        rtcIntersect16(valid, scene, &context, &packet);
        for (int i = 0; i < 16; ++i)
        {
          frameHits += packet.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
        }
      }
      times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      hits = frameHits;
    }
    std::vector<double> sorted = times;
    std::sort(sorted.begin(), sorted.end());
    nlohmann::json out = { { "triangles", triangles.size() / 3 }, { "threads", threads }, { "build", build },
      { "frames", times }, { "median", sorted[sorted.size() / 2] }, { "min", sorted.front() },
      { "hit", double(hits) / (double(tiles) * tiles * 16) }, { "width", tiles * 4 } };
    std::cout << out.dump() << "\n";
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  catch (const std::exception& e)
  {
    std::cerr << "isokd-embree-anchor: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
