// isokd verify: random rays, every intersection method on the kD-tree and the grid, against
// the reference first hit (plane-crossing cell walk + branch-and-bound root isolation).
#include "Commands.h"
#include "CommonOptions.h"
#include "ProgressLine.h"

#include "isokd/Verification.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>

namespace isokd::cli
{

namespace
{
struct VerifyCommandOptions
{
  InputOptions input;
  TraceOptions trace;
  std::int64_t rays = 100000;
  std::uint64_t seed = 1;
  double tolerance = 1e-3;
  bool json = false;
};

int run(const VerifyCommandOptions& o)
{
  const io::LoadedVolume volume = o.input.load();
  const BuiltAccelerator tree = buildAccelerator(volume.view, Acceleration::KdTree, o.trace);
  const BuiltAccelerator grid = buildAccelerator(volume.view, Acceleration::UniformGrid, o.trace);
  VerifyOptions options;
  options.rays = o.rays;
  options.seed = o.seed;
  options.tolerance = o.tolerance;
  options.threads = o.trace.threads;
  ProgressLine progress("verifying");
  options.progress = progress.callback();
  const VerifyReport report = verifyFirstHits(volume.view, o.trace.iso, *grid.grid, *tree.tree, options);
  progress.finish();
  std::int64_t exactMismatches = 0;
  for (const MethodVerification& m : report.methods)
  {
    exactMismatches += m.method == IntersectionMethod::Exact ? m.mismatches : 0;
  }
  if (o.json)
  {
    nlohmann::json j;
    for (const MethodVerification& m : report.methods)
    {
      nlohmann::json entry{ { "rays", m.rays }, { "mismatches", m.mismatches }, { "grazing", m.grazing },
        { "reference_hits", report.referenceHits }, { "grazing_rays", report.grazingRays } };
      for (std::size_t a = 0; a < options.accelerations.size(); ++a)
      {
        const MismatchCounts& c = m.perAcceleration[a];
        entry[nameOf(options.accelerations[a])] = { { "misses", c.misses }, { "false_hits", c.falseHits },
          { "wrong_distance", c.wrongDistance } };
      }
      j[nameOf(m.method)] = entry;
    }
    std::cout << j.dump(2) << "\n";
  }
  else
  {
    std::printf("%s\n", describeVolume(o.input.file, volume.view).c_str());
    std::printf("%lld rays (seed %llu), %lld hit the reference surface, %lld grazing; tolerance %g cells\n\n",
      (long long)report.rays, (unsigned long long)o.seed, (long long)report.referenceHits,
      (long long)report.grazingRays, o.tolerance);
    std::printf("%-9s %-7s %9s %11s %15s %11s %9s\n", "method", "accel", "misses", "false hits", "wrong distance",
      "mismatches", "grazing");
    for (const MethodVerification& m : report.methods)
    {
      for (std::size_t a = 0; a < options.accelerations.size(); ++a)
      {
        const MismatchCounts& c = m.perAcceleration[a];
        std::printf("%-9s %-7s %9lld %11lld %15lld", nameOf(m.method), nameOf(options.accelerations[a]),
          (long long)c.misses, (long long)c.falseHits, (long long)c.wrongDistance);
        if (a == 0)
        {
          std::printf(" %11lld %9lld  (%.4f%% of rays)\n", (long long)m.mismatches, (long long)m.grazing,
            100.0 * double(m.mismatches) / double(std::max<std::int64_t>(1, m.rays)));
        }
        else
        {
          std::printf("\n");
        }
      }
    }
    std::printf("\nexact: %s\n", exactMismatches == 0 ? "0 mismatches" : "MISMATCHES against the reference");
  }
  return exactMismatches == 0 ? 0 : VerificationFailed;
}
} // namespace

void addVerifyCommand(CLI::App& app)
{
  auto options = std::make_shared<VerifyCommandOptions>();
  CLI::App* command = app.add_subcommand("verify",
    "compare first hits of every method on the kD-tree and the grid with a reference root finder; "
    "exit status 2 when the exact method has mismatches");
  options->input.add(*command);
  options->trace.add(*command, false);
  command->add_option("--rays", options->rays, "number of random rays")->check(positive())->capture_default_str();
  command->add_option("--seed", options->seed, "seed of the ray sequence")->capture_default_str();
  command->add_option("--tolerance", options->tolerance, "allowed first-hit distance error, in cell widths")
    ->check(positive())
    ->capture_default_str();
  command->add_flag("--json", options->json, "print one JSON object keyed by method");
  command->callback(
    [options]
    {
      const int status = run(*options);
      if (status != 0)
      {
        throw CLI::RuntimeError(status);
      }
    });
}

} // namespace isokd::cli
