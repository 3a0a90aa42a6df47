// The strongest CPU anchor: Embree 3 from C++ tracing the flying-edges mesh of an iso-surface
// with 16-wide ray packets (rtcIntersect16, coherent context) over 4x4 pixel tiles on OpenMP
// threads, the same pinhole camera as ../shared/bench/anchors_embree.py (primary rays, no
// shading). Input: what anchors_vtk.py wrote: the mesh as NumPy files <prefix>_verts.npy
// (float32, x y z per vertex) and <prefix>_tris.npy (int32, 3 indices per triangle), and
// <prefix>_camera.json. Output: one JSON line with the BVH build time and the frame times.
// With --shadow dx,dy,dz each first hit whose normal faces the light also traces one shadow ray
// towards that directional light (rtcOccluded16, coherent); with --ao N R, N ambient-occlusion
// rays of length R (rtcOccluded16 per sample, incoherent), cosine-weighted Hammersley
// directions over the hit's normal turned per pixel by the hash IsoKD uses (Occlusion.h). The
// rays start 1e-4 of the mesh's diagonal off the surface along its normal (Embree's usual
// offset: a triangle mesh has no exact start point). With --opacity A the surface is translucent
// under IsoKD's rule (Crossings.h): the rays of a packet that hit go on from just past their
// hit (rtcIntersect16 again, tnear = t + that offset), alpha += (1 - alpha) A per crossing,
// until alpha passes 0.99 or they leave the mesh; "crossings" counts them.
//
//   isokd-embree-anchor <prefix> <threads> <frames> [--shadow dx,dy,dz] [--ao N R] [--opacity A]
#include <embree3/rtcore.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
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
double dot(const Vec& a, const Vec& b)
{
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

/// IsoKD's per-pixel rotation and sample set of ambient-occlusion rays (kernels/Occlusion.h).
std::uint64_t pixelHash(std::uint64_t x)
{
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
double radicalInverse(std::uint32_t n)
{
  n = (n << 16) | (n >> 16);
  n = ((n & 0x00ff00ffu) << 8) | ((n & 0xff00ff00u) >> 8);
  n = ((n & 0x0f0f0f0fu) << 4) | ((n & 0xf0f0f0f0u) >> 4);
  n = ((n & 0x33333333u) << 2) | ((n & 0xccccccccu) >> 2);
  n = ((n & 0x55555555u) << 1) | ((n & 0xaaaaaaaau) >> 1);
  return double(n) * 0x1p-32;
}
Vec aoDirection(const Vec& n, int sample, int samples, std::uint64_t pixel)
{
  const double sign = std::copysign(1.0, n.z), a = -1.0 / (sign + n.z), b = n.x * n.y * a;
  const Vec tangent{ 1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x }, bitangent{ b, sign + n.y * n.y * a, -n.y };
  const double turn = double(pixelHash(pixel) >> 11) * 0x1p-53;
  const double u = (sample + 0.5) / samples, v = radicalInverse(std::uint32_t(sample)) + turn;
  const double phi = 2.0 * M_PI * (v - std::floor(v)), r = std::sqrt(u);
  return normalize(tangent * (r * std::cos(phi)) + bitangent * (r * std::sin(phi)) + n * std::sqrt(1.0 - u));
}

/// Occlusion rays from the 16 hits of `hits` (lanes `valid`) along `direction(i)` over
/// (offset, length]: rtcOccluded16; returns the rays that met the mesh.
template<class Direction>
int occluded16(RTCScene scene, const int valid[16], const Vec point[16], const Vec normal[16], double offset,
  double length, bool coherent, Direction&& direction)
{
  alignas(64) RTCRay16 rays;
  alignas(64) int active[16];
  for (int i = 0; i < 16; ++i)
  {
    active[i] = valid[i];
    const Vec d = direction(i), o = point[i] + normal[i] * offset;
    rays.org_x[i] = float(o.x);
    rays.org_y[i] = float(o.y);
    rays.org_z[i] = float(o.z);
    rays.dir_x[i] = float(d.x);
    rays.dir_y[i] = float(d.y);
    rays.dir_z[i] = float(d.z);
    rays.tnear[i] = 0.0f;
    rays.tfar[i] = float(length);
    rays.mask[i] = 0xFFFFFFFFu;
    rays.time[i] = 0.0f;
    rays.flags[i] = 0;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  rtcOccluded16(active, scene, &context, &rays);
  int blocked = 0;
  for (int i = 0; i < 16; ++i)
  {
    blocked += active[i] && rays.tfar[i] == -INFINITY;
  }
  return blocked;
}
} // namespace

/// The rays of `packet` that hit go on behind their crossings of a translucent surface of
/// `opacity` until their alpha passes 0.99 (IsoKD's rule) or they miss; `packet` keeps the
/// first hits. Returns the crossings.
long goOnThroughTranslucentSurfaces(
  RTCScene scene, RTCIntersectContext& context, const RTCRayHit16& packet, double opacity, double offset)
{
  alignas(64) RTCRayHit16 next = packet;
  alignas(64) int active[16];
  double alpha[16] = {};
  long crossings = 0;
  for (;;)
  {
    bool any = false;
    for (int i = 0; i < 16; ++i)
    {
      active[i] = 0;
      if (next.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID)
      {
        continue; // missed, or done before this round
      }
      ++crossings;
      alpha[i] += (1.0 - alpha[i]) * opacity;
      next.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      if (alpha[i] < 0.99)
      {
        active[i] = -1;
        any = true;
        next.ray.tnear[i] = next.ray.tfar[i] + float(offset);
        next.ray.tfar[i] = INFINITY;
      }
    }
    if (!any)
    {
      return crossings;
    }
    rtcIntersect16(active, scene, &context, &next);
  }
}

int main(int argc, char* argv[])
{
  if (argc < 4)
  {
    std::cerr << "usage: isokd-embree-anchor <prefix> <threads> <frames>\n";
    return 1;
  }
  const std::string prefix = argv[1];
  const int threads = std::stoi(argv[2]), frames = std::stoi(argv[3]);
  bool shadow = false;
  Vec light{ 0.0, 0.0, 1.0 };
  int aoSamples = 0;
  double aoRadius = 0.0, opacity = 1.0;
  for (int a = 4; a < argc; ++a)
  {
    const std::string option = argv[a];
    if (option == "--shadow" && a + 1 < argc)
    {
      double x, y, z;
      if (std::sscanf(argv[++a], "%lf,%lf,%lf", &x, &y, &z) != 3)
      {
        std::cerr << "isokd-embree-anchor: --shadow takes dx,dy,dz\n";
        return 1;
      }
      shadow = true;
      light = normalize({ x, y, z });
    }
    else if (option == "--ao" && a + 2 < argc)
    {
      aoSamples = std::stoi(argv[++a]);
      aoRadius = std::stod(argv[++a]);
    }
    else if (option == "--opacity" && a + 1 < argc)
    {
      opacity = std::stod(argv[++a]);
      if (!(opacity > 0.0 && opacity <= 1.0))
      {
        std::cerr << "isokd-embree-anchor: --opacity takes a value in (0, 1]\n";
        return 1;
      }
    }
    else
    {
      std::cerr << "isokd-embree-anchor: unknown option " << option << "\n";
      return 1;
    }
  }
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
    Vec lo{ INFINITY, INFINITY, INFINITY }, hi{ -INFINITY, -INFINITY, -INFINITY };
    for (std::size_t n = 0; n + 2 < vertices.size(); n += 3)
    {
      lo = { std::min(lo.x, double(vertices[n])), std::min(lo.y, double(vertices[n + 1])),
        std::min(lo.z, double(vertices[n + 2])) };
      hi = { std::max(hi.x, double(vertices[n])), std::max(hi.y, double(vertices[n + 1])),
        std::max(hi.z, double(vertices[n + 2])) };
    }
    const double offset = 1e-4 * std::sqrt(dot(hi - lo, hi - lo));

    const Vec eye = vec(camera["position"]), focal = vec(camera["focal"]), up = vec(camera["up"]);
    const Vec d = normalize(focal - eye), r = normalize(cross(d, up)), u = cross(r, d);
    const double h = std::tan(camera["angle"].get<double>() * M_PI / 360.0);
    const int tiles = W / 4;
    std::vector<double> times;
    long hits = 0, occluded = 0, crossings = 0;
    for (int frame = 0; frame < frames; ++frame)
    {
      const auto start = std::chrono::steady_clock::now();
      long frameHits = 0, blocked = 0, frameCrossings = 0;
#pragma omp parallel for schedule(dynamic, 16) num_threads(threads) reduction(+ : frameHits, blocked, frameCrossings)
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
        if (opacity < 1.0)
        {
          frameCrossings += goOnThroughTranslucentSurfaces(scene, context, packet, opacity, offset);
        }
        alignas(64) int hit[16];
        Vec point[16], normal[16];
        for (int i = 0; i < 16; ++i)
        {
          hit[i] = packet.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID ? -1 : 0;
          frameHits += hit[i] != 0;
          const Vec dir{ packet.ray.dir_x[i], packet.ray.dir_y[i], packet.ray.dir_z[i] };
          point[i] = hit[i] ? eye + dir * packet.ray.tfar[i] : eye; // finite in every lane, as Embree checks
          const Vec ng{ packet.hit.Ng_x[i], packet.hit.Ng_y[i], packet.hit.Ng_z[i] };
          // A degenerate triangle (flying edges makes some) has no normal: face the viewer.
          normal[i] = hit[i] && dot(ng, ng) > 0.0 && std::isfinite(dot(ng, ng)) ? normalize(ng) : dir * -1.0;
          normal[i] = dot(normal[i], dir) > 0.0 ? normal[i] * -1.0 : normal[i]; // towards the viewer
        }
        if (shadow)
        {
          alignas(64) int lit[16];
          for (int i = 0; i < 16; ++i)
          {
            lit[i] = hit[i] && dot(normal[i], light) > 0.0 ? -1 : 0;
          }
          blocked += occluded16(scene, lit, point, normal, offset, INFINITY, true, [&](int) { return light; });
        }
        for (int sample = 0; sample < aoSamples; ++sample)
        {
          blocked += occluded16(scene, hit, point, normal, offset, aoRadius, false,
            [&](int i)
            {
              const std::uint64_t pixel = std::uint64_t(y0 + i / 4) * W + x0 + i % 4;
              return aoDirection(normal[i], sample, aoSamples, pixel);
            });
        }
      }
      occluded = blocked;
      crossings = frameCrossings;
      times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      hits = frameHits;
    }
    std::vector<double> sorted = times;
    std::sort(sorted.begin(), sorted.end());
    nlohmann::json out = { { "triangles", triangles.size() / 3 }, { "threads", threads }, { "build", build },
      { "frames", times }, { "median", sorted[sorted.size() / 2] }, { "min", sorted.front() },
      { "hit", double(hits) / (double(tiles) * tiles * 16) }, { "width", tiles * 4 }, { "occluded", occluded },
      { "crossings", crossings } };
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
