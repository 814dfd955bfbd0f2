#pragma once
// Figures of `psplab report`: whitespace-separated data files for gnuplot and gnuplot scripts that
// write SVG, kept next to the figures so that anyone can re-plot them (`cd docs/results && gnuplot
// figures/NAME.gp`). Numbers are written with 7 significant digits, locale-free.
#include <filesystem>
#include <string>
#include <vector>

#include "server/report/runs.hpp"

namespace psplab {

/// Writes `rows` under a "# col col …" header to `file` (creating its folder).
void write_data(const std::filesystem::path& file, const std::vector<std::string>& columns,
                const std::vector<std::vector<double>>& rows);

/// The columns of write_trace, 1-based as gnuplot counts them.
namespace trace_column {
inline constexpr int time = 1, tool_desired = 2, tool = 5, tool_error_um = 8, angle_desired = 9, angle = 12,
                     angle_error_mrad = 15, torque = 18, rules = 21;
}
/// A run's trace as a data file (tool in mm, tool error in µm, angles in rad, errors in mrad).
void write_trace(const std::filesystem::path& file, const std::vector<TracePoint>& trace);

/// Writes `body` (plot commands) to DIR/figures/NAME.gp behind the SVG terminal settings, runs
/// gnuplot on it in DIR and returns the SVG's path relative to DIR. Throws std::runtime_error
/// when gnuplot fails or writes no figure.
std::string plot(const std::filesystem::path& dir, const std::string& name, int width, int height,
                 const std::string& body);

/// `gnuplot --version`, or "" when it cannot be run.
std::string gnuplot_version();

/// The gnuplot commands of one panel of a write_trace file: the three joints' desired (dashed)
/// and actual motor angles, under `title`, with `range` (e.g. "set xrange [0:4]\n").
std::string angle_panel(const std::string& file, const std::string& title, const std::string& range);

/// One panel of the three joints' angle errors [mrad] of a write_trace file.
std::string error_panel(const std::string& file, const std::string& title);

/// One 3D panel of the desired (dashed) and actual tool paths [mm] of a write_trace file.
std::string path_panel(const std::string& file, const std::string& title);

}  // namespace psplab
