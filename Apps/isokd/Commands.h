// The subcommands of `isokd`; each registers its options and its action on the app.
#pragma once

namespace CLI
{
class App;
}

namespace isokd::cli
{
void addRenderCommand(CLI::App& app);
void addStatsCommand(CLI::App& app);
void addVerifyCommand(CLI::App& app);
void addGenerateCommand(CLI::App& app);
void addPickCommand(CLI::App& app);

/// Exit status of `isokd verify` when the exact method disagrees with the reference.
constexpr int VerificationFailed = 2;
} // namespace isokd::cli
