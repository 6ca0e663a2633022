#pragma once
// Running gnuplot without ever letting it (or a shell) interpret user text. Titles, labels,
// run names, file and column names reach the script only as gnuplot_string() expressions,
// built from character codes, so no byte of them is ever parsed as gnuplot syntax (quotes,
// backquotes, `system()`, macros, newlines); gnuplot is started by posix_spawn with an argv,
// never through a shell.
#include <filesystem>
#include <string>

#include "child_process.hpp"

namespace zmpctl::app {

/// A gnuplot string expression whose value is @p text byte for byte (NUL bytes dropped), e.g.
/// `sprintf("%c%c", 72, 105)` for "Hi"; `""` for an empty string.
std::string gnuplot_string(const std::string& text);

/// gnuplot on PATH (searched here, no shell), or an empty path if it is not installed.
std::filesystem::path find_gnuplot();

/// Run @p gnuplot on @p script with stdout and stderr into @p log.
ChildStatus run_gnuplot(const std::filesystem::path& gnuplot, const std::filesystem::path& script,
                        const std::filesystem::path& log);

}  // namespace zmpctl::app
