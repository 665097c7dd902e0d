// Pieces every subcommand shares: exception -> exit code mapping, messages.
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace shadelab::cli {

// Runs a subcommand body and maps exceptions to the documented exit codes:
// UsageError -> 2, InputError -> 3, OutputError -> 4, anything else -> 1.
// Messages go to stderr prefixed with "shadelab: error: ".
int guarded(const std::function<int()>& body);

void warn(const std::string& message);  // "shadelab: warning: ..." on stderr

// The closest of `candidates` to `word` (edit distance), or "" if none is close.
std::string closest(const std::string& word, const std::vector<std::string>& candidates);

// The command line as run (from /proc/self/cmdline, quoted where needed), for
// JSON reports that say how to reproduce them; `fallback` when unreadable.
std::string command_line(const std::string& fallback);

// The text appended to every --help: exit codes.
extern const char* const kExitCodesHelp;

// A subcommand of `parent` whose --help ends with `footer` (if any) and the
// exit codes.
CLI::App* add_command(CLI::App& parent, const std::string& name, const std::string& summary, const std::string& footer = "");
// When `cmd` runs: `body` through guarded(), its exit code into `exit_code`.
void on_run(CLI::App& cmd, int& exit_code, std::function<int()> body);

// Each subcommand registers itself on the app. The callback stores its exit
// code in `exit_code`.
void add_render_command(CLI::App& app, int& exit_code);
void add_gen_command(CLI::App& app, int& exit_code);
void add_diff_command(CLI::App& app, int& exit_code);
void add_convergence_command(CLI::App& app, int& exit_code);
void add_bench_command(CLI::App& app, int& exit_code);
void add_compare_command(CLI::App& app, int& exit_code);
void add_study_command(CLI::App& app, int& exit_code);
void add_budget_command(CLI::App& app, int& exit_code);
void add_models_command(CLI::App& app, int& exit_code);

// Loads every `--plugin PATH` given before the subcommand (they must be
// loaded before the subcommands list the models). Returns an exit code: 0,
// or kExitUsage / kExitInput after printing the error.
int load_plugin_flags(int argc, char** argv);
void add_serve_command(CLI::App& app, int& exit_code);

}  // namespace shadelab::cli
